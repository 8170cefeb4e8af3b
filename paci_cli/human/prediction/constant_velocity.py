"""Constant velocity: each capsule end keeps the velocity of its last two samples.

The velocity of an end is the finite difference of its positions in the last two samples of
its part, ``(p_k - p_{k-1}) / (stamp_k - stamp_{k-1})``; a part seen once (or re-appearing)
stands still. The prediction has no uncertainty model: the swept capsules are not inflated,
so sensor noise shows up as velocity noise (±2·noise/Δt per coordinate).
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from paci_cli.human.prediction.base import EMPTY_MOTION, Motion
from paci_cli.kin.collision import CapsuleSet
from paci_cli.kin.robot import FloatArray

MIN_INTERVAL = 1e-6
"""Samples closer than this [s] give no velocity (the previous one is kept)."""


class ConstantVelocity:
    """Each capsule end keeps the velocity of its last two samples (finite differences)."""

    kind: ClassVar[str] = "constant_velocity"
    uncertain: ClassVar[bool] = False

    def __init__(self, noise: float = 0.0) -> None:
        self.noise = noise
        self._last: dict[str, tuple[float, FloatArray, FloatArray]] = {}
        """Per part: (stamp [s], ends (2, 3) [m], end velocities (2, 3) [m/s])."""
        self._motion = EMPTY_MOTION

    def observe(self, stamp: float, names: tuple[str, ...], capsules: CapsuleSet) -> None:
        """Difference this sample against the part's previous one."""
        seen: dict[str, tuple[float, FloatArray, FloatArray]] = {}
        for k, name in enumerate(names):
            ends = np.array([capsules.starts[k], capsules.ends[k]], dtype=float)
            velocity = np.zeros((2, 3))
            previous = self._last.get(name)
            if previous is not None:
                interval = stamp - previous[0]
                if interval > MIN_INTERVAL:
                    velocity = (ends - previous[1]) / interval
                else:
                    velocity = previous[2]
            seen[name] = (stamp, ends, velocity)
        self._last = seen
        n = len(names)
        velocities = [seen[name][2] for name in names]
        self._motion = Motion(
            stamp,
            names,
            np.array(capsules.starts, dtype=float).reshape(n, 3),
            np.array(capsules.ends, dtype=float).reshape(n, 3),
            np.array([v[0] for v in velocities]).reshape(n, 3),
            np.array([v[1] for v in velocities]).reshape(n, 3),
            np.array(capsules.radii, dtype=float).reshape(n),
            np.zeros((n, 4)),
        )

    def motion(self) -> Motion:
        """The last sample, moving at its finite-difference velocities."""
        return self._motion


Predictor = ConstantVelocity
"""The name the registry looks the class up by."""
