"""Sensor emulation: sample a trace like a real sensor (rate, noise, latency, stale parts)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple, Protocol

import numpy as np

from paci_cli.human.trace import HumanTrace
from paci_cli.kin.collision import CapsuleSet

EMPTY = CapsuleSet(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0))


class SensorReading(NamedTuple):
    """What the robot knows of the human at one control cycle.

    Attributes:
        sample: sensor sample number (changes when a new sample arrives), -1 before the first.
        stamp: capture time of the sample [s].
        names: body part names, one per capsule.
        capsules: the parts as capsules in the base frame [m].
        fault: why the reading cannot be trusted (stale part, invalid value), or ``None``.
    """

    sample: int
    stamp: float
    names: tuple[str, ...]
    capsules: CapsuleSet
    fault: str | None


class Sensor(Protocol):
    """Anything that gives the latest reading at control time ``t`` [s].

    ``noise`` bounds how far a sensed capsule end may be from the true one [m] (0 for an
    exact source): the loop allows for it before it calls a detour's clearance violated.
    """

    noise: float

    def read(self, t: float) -> SensorReading:
        """The latest reading available at time ``t``."""
        ...


@dataclass(frozen=True, slots=True)
class SensorOptions:
    """Emulated sensor settings.

    Attributes:
        rate: samples per second [Hz] (zero-order hold between them).
        noise: half-width of the uniform noise on every coordinate [m].
        latency: delay from capture to availability [s].
        stale_after: a part whose trace rows stop for longer than this is a sensor fault [s];
            ``None`` disables the check.
        seed: seed of the noise.
    """

    rate: float = 5.0
    noise: float = 0.01
    latency: float = 0.0
    stale_after: float | None = None
    seed: int = 0

    def __post_init__(self) -> None:
        if not (self.rate > 0 and self.noise >= 0 and self.latency >= 0):
            raise ValueError("sensor rate must be > 0, noise and latency >= 0")
        if self.stale_after is not None and self.stale_after <= 0:
            raise ValueError("stale_after must be > 0")


class EmulatedSensor:
    """Samples a :class:`HumanTrace` at ``rate``; each part keeps its last row until the next."""

    def __init__(self, trace: HumanTrace, options: SensorOptions | None = None) -> None:
        self.trace = trace
        self.options = options or SensorOptions()
        self.noise = self.options.noise
        self._tracks = {name: track.arrays() for name, track in trace.parts.items()}
        self._cached: SensorReading | None = None
        self._valid_from = math.inf
        self._valid_until = -math.inf

    def read(self, t: float) -> SensorReading:
        """The latest sample available at ``t`` (capture at k / rate, available after latency)."""
        if self._valid_from <= t < self._valid_until and self._cached is not None:
            return self._cached
        o = self.options
        k = math.floor((t - o.latency) * o.rate + 1e-9)
        if k < 0:
            return SensorReading(-1, 0.0, (), EMPTY, None)
        if self._cached is not None and self._cached.sample == k:
            return self._cached
        stamp = k / o.rate
        rng = np.random.default_rng([o.seed, k])
        names: list[str] = []
        starts, ends, radii = [], [], []
        fault = None
        for name, (times, s, e, r) in self._tracks.items():
            i = int(np.searchsorted(times, stamp + 1e-9, side="right")) - 1
            if i < 0:
                continue
            if o.stale_after is not None and stamp - times[i] > o.stale_after and fault is None:
                fault = f"part '{name}' not refreshed for {stamp - times[i]:.2f} s"
            names.append(name)
            jitter = rng.uniform(-o.noise, o.noise, 6) if o.noise > 0 else np.zeros(6)
            starts.append(s[i] + jitter[:3])
            ends.append(e[i] + jitter[3:])
            radii.append(r[i])
        capsules = CapsuleSet(np.array(starts), np.array(ends), np.array(radii)) if names else EMPTY
        reading = SensorReading(k, stamp, tuple(names), capsules, fault)
        self._cached = reading
        self._valid_from = k / o.rate + o.latency - 1e-9 / o.rate
        self._valid_until = (k + 1) / o.rate + o.latency - 1e-9 / o.rate
        return reading
