"""The predictor contract: fold in sensed samples, forecast each body part's capsule ahead.

A predictor sees the sensor's samples (capture stamp, part names, capsules) one after the
other and answers, at any time, with a :class:`Motion`: where each part's capsule ends will be
``lead`` seconds after the last sample, and how uncertain that is. Every built-in predictor
extrapolates linearly (constant velocity), so a motion is the ends and their velocities.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Protocol, runtime_checkable

import numpy as np

from paci_cli.kin.collision import CapsuleSet
from paci_cli.kin.robot import FloatArray


@dataclass(frozen=True)
class Motion:
    """Each part's capsule ends, their velocities and uncertainty at the last sample.

    Attributes:
        stamp: capture time of the sample the motion starts from [s].
        names: body part names, one per row.
        starts, ends: capsule ends at ``stamp`` [m], shape (n, 3).
        start_velocity, end_velocity: their velocities [m/s], shape (n, 3).
        radii: capsule radii [m], shape (n,).
        variance: the position variance of each part over the lead, as polynomial
            coefficients ``(c0, c1, c2, c3)`` [m², m²/s, m²/s², m²/s³] per row:
            variance(τ) = c0 + c1·τ + c2·τ² + c3·τ³ (zeros: no uncertainty).
    """

    stamp: float
    names: tuple[str, ...]
    starts: FloatArray
    ends: FloatArray
    start_velocity: FloatArray
    end_velocity: FloatArray
    radii: FloatArray
    variance: FloatArray

    def at(self, lead: float) -> CapsuleSet:
        """The parts' capsules ``lead`` seconds after the sample [m] (uninflated)."""
        return CapsuleSet(
            self.starts + self.start_velocity * lead,
            self.ends + self.end_velocity * lead,
            self.radii.copy(),
        )

    def sigma(self, lead: float) -> FloatArray:
        """Standard deviation of each part's predicted position at ``lead`` [m]."""
        c = self.variance
        value: FloatArray = c[:, 0] + lead * (c[:, 1] + lead * (c[:, 2] + lead * c[:, 3]))
        root: FloatArray = np.sqrt(np.maximum(value, 0.0))
        return root

    @property
    def speed(self) -> FloatArray:
        """Each part's fastest end speed [m/s]."""
        if len(self.names) == 0:
            return np.zeros(0)
        fastest: FloatArray = np.maximum(
            np.linalg.norm(self.start_velocity, axis=1), np.linalg.norm(self.end_velocity, axis=1)
        )
        return fastest


def still(stamp: float, names: tuple[str, ...], capsules: CapsuleSet) -> Motion:
    """A motion in which nothing moves and nothing is uncertain."""
    n = len(names)
    return Motion(
        stamp,
        names,
        np.array(capsules.starts, dtype=float).reshape(n, 3),
        np.array(capsules.ends, dtype=float).reshape(n, 3),
        np.zeros((n, 3)),
        np.zeros((n, 3)),
        np.array(capsules.radii, dtype=float).reshape(n),
        np.zeros((n, 4)),
    )


@runtime_checkable
class Predictor(Protocol):
    """What the online module asks of a predictor (one instance per run, fed every sample).

    ``kind`` is its registered name; ``uncertain`` tells whether :attr:`Motion.variance` means
    anything (the swept capsules are then inflated by it).
    """

    kind: ClassVar[str]
    uncertain: ClassVar[bool]

    def observe(self, stamp: float, names: tuple[str, ...], capsules: CapsuleSet) -> None:
        """Fold in one sensor sample captured at ``stamp`` [s]."""
        ...

    def motion(self) -> Motion:
        """Each part's motion from the last sample folded in."""
        ...


class PredictorFactory(Protocol):
    """A predictor class: built from the source's measurement noise and its parameters."""

    kind: ClassVar[str]
    uncertain: ClassVar[bool]
    __doc__: str | None

    def __call__(self, noise: float) -> Predictor:
        """A fresh predictor for a source whose ends are within ±``noise`` [m] of the truth."""
        ...


EMPTY_MOTION = still(0.0, (), CapsuleSet(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0)))
"""The motion before any sample."""
