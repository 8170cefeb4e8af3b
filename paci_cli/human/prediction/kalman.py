"""Constant-velocity Kalman filter per capsule end, with the source's measurement noise.

Each coordinate of each capsule end is a state ``(position, velocity)`` moving at constant
velocity, driven by white-noise acceleration of spectral density ``process_noise`` [m²/s³]
(the discrete model ``Q = q·[[Δt³/3, Δt²/2], [Δt²/2, Δt]]``) and measured with the variance of
the source's uniform ±noise, ``noise²/3`` [m²]. The coordinates share one 2×2 covariance per
part (same model, same samples), so the filter is a handful of numpy operations per sample.
The predicted position's variance over a lead τ is ``P_pp + 2·P_pv·τ + P_vv·τ² + q·τ³/3``;
the swept capsules are inflated by it.

A small, exact filter in numpy rather than filterpy: it needs the shared covariance and the
variance polynomial, which a per-end filterpy ``KalmanFilter`` would compute six times over.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from paci_cli.human.prediction.base import EMPTY_MOTION, Motion
from paci_cli.kin.collision import CapsuleSet
from paci_cli.kin.robot import FloatArray

PROCESS_NOISE = 0.005
"""Default spectral density of the white-noise acceleration [m²/s³]."""

INITIAL_SPEED = 0.3
"""Standard deviation of a newly seen part's velocity [m/s] (it starts at rest)."""

MIN_MEASUREMENT_VARIANCE = 1e-8
"""Floor of the measurement variance [m²] (an exact source would make the gain singular)."""


class _Track:
    """One part: ends and velocities ``x`` (2 ends, 3 coordinates, 2), covariance ``P``."""

    __slots__ = ("covariance", "stamp", "state")

    def __init__(self, stamp: float, ends: FloatArray, measurement: float) -> None:
        self.stamp = stamp
        self.state = np.zeros((2, 3, 2))
        self.state[:, :, 0] = ends
        self.covariance = np.diag([measurement, INITIAL_SPEED**2])


class KalmanPredictor:
    """Constant-velocity Kalman filter per capsule end (measurement noise from the source)."""

    kind: ClassVar[str] = "kalman"
    uncertain: ClassVar[bool] = True

    def __init__(self, noise: float = 0.0, process_noise: float = PROCESS_NOISE) -> None:
        if not (math.isfinite(noise) and noise >= 0):
            raise ValueError(f"noise {noise!r} m must be >= 0")
        if not (math.isfinite(process_noise) and process_noise > 0):
            raise ValueError(f"process noise {process_noise!r} m²/s³ must be > 0")
        self.measurement = max(noise * noise / 3.0, MIN_MEASUREMENT_VARIANCE)
        self.process_noise = process_noise
        self._tracks: dict[str, _Track] = {}
        self._motion = EMPTY_MOTION

    def _step(self, track: _Track, stamp: float, ends: FloatArray) -> None:
        dt = stamp - track.stamp
        x, p = track.state, track.covariance
        if dt > 0:
            f = np.array([[1.0, dt], [0.0, 1.0]])
            q = self.process_noise * np.array([[dt**3 / 3.0, dt**2 / 2.0], [dt**2 / 2.0, dt]])
            x = x @ f.T
            p = f @ p @ f.T + q
        gain = p[:, 0] / (p[0, 0] + self.measurement)
        innovation = ends - x[:, :, 0]
        x = x + innovation[:, :, None] * gain
        p = p - np.outer(gain, p[0, :])
        track.state, track.covariance, track.stamp = x, (p + p.T) / 2.0, max(stamp, track.stamp)

    def observe(self, stamp: float, names: tuple[str, ...], capsules: CapsuleSet) -> None:
        """Predict every part's track to ``stamp`` and correct it by the sample."""
        tracks: dict[str, _Track] = {}
        for k, name in enumerate(names):
            ends = np.array([capsules.starts[k], capsules.ends[k]], dtype=float)
            track = self._tracks.get(name)
            if track is None or stamp < track.stamp:
                track = _Track(stamp, ends, self.measurement)
            else:
                self._step(track, stamp, ends)
            tracks[name] = track
        self._tracks = tracks
        n = len(names)
        states = [tracks[name].state for name in names]
        variance = np.zeros((n, 4))
        for k, name in enumerate(names):
            p = tracks[name].covariance
            variance[k] = (p[0, 0], 2.0 * p[0, 1], p[1, 1], self.process_noise / 3.0)
        self._motion = Motion(
            stamp,
            names,
            np.array([s[0, :, 0] for s in states]).reshape(n, 3),
            np.array([s[1, :, 0] for s in states]).reshape(n, 3),
            np.array([s[0, :, 1] for s in states]).reshape(n, 3),
            np.array([s[1, :, 1] for s in states]).reshape(n, 3),
            np.array(capsules.radii, dtype=float).reshape(n),
            variance,
        )

    def motion(self) -> Motion:
        """The filtered ends and velocities with their position variance over the lead."""
        return self._motion


Predictor = KalmanPredictor
"""The name the registry looks the class up by."""
