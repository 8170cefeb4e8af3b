"""Online planning attempts as the controllers see them: the problem posed, the attempt's result.

An attempt is computed at once but takes simulated time (:mod:`paci_cli.run.latency`): the
robot stays stopped until the attempt's latency has passed, then follows the detour (or learns
that there is none). A failed problem is not posed again until it has changed — the robot moved
or a human part moved by more than the sensor noise (:meth:`Problem.change`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from paci_cli.kin.collision import CapsuleSet
from paci_cli.kin.robot import FloatArray
from paci_cli.run.replanning import Detour, Work

START_TOLERANCE = 1e-3
"""A start that moved more than this on any joint [rad] makes a new problem."""


class Problem(NamedTuple):
    """A planning problem: where the robot stopped and the human as sensed.

    Attributes:
        start: the stop configuration [rad]; capsules: the sensed human parts [m].
    """

    start: FloatArray
    capsules: CapsuleSet

    def change(self, newer: Problem, noise: float) -> str | None:
        """How ``newer`` differs from this problem, or ``None`` when it is the same.

        Args:
            newer: the problem as it stands now.
            noise: how far a sensed capsule end may move without the human moving [m].
        """
        moved = float(np.abs(newer.start - self.start).max()) if len(self.start) else 0.0
        if moved > START_TOLERANCE:
            return f"the robot moved {moved:.3f} rad"
        a, b = self.capsules, newer.capsules
        if a is b and noise >= 0:  # the same sensor sample (asked every cycle while it lasts)
            return None
        if len(a.radii) != len(b.radii):
            return f"{len(b.radii)} human parts sensed instead of {len(a.radii)}"
        if not len(a.radii):
            return None
        shift = _shift(a, b)
        if shift > noise:
            return f"the human moved {shift * 1000:.0f} mm"
        return None


_last_shift: tuple[CapsuleSet, CapsuleSet, float] | None = None


def _shift(a: CapsuleSet, b: CapsuleSet) -> float:
    """How far the capsules moved from ``a`` to ``b`` [m]: largest end shift + radius change.

    Remembered for the last pair: a failed problem is compared with the same sample every
    cycle until the next sample arrives.
    """
    global _last_shift
    last = _last_shift
    if last is not None and last[0] is a and last[1] is b:
        return last[2]
    shift = float(
        max(np.abs(a.starts - b.starts).max(), np.abs(a.ends - b.ends).max())
        + np.abs(a.radii - b.radii).max()
    )
    _last_shift = (a, b, shift)
    return shift


class Attempt(NamedTuple):
    """One online planning attempt.

    Attributes:
        kind: ``replan`` or ``reconnect``; trigger: why it was posed;
        started: when it was posed [s]; detour: the way around, or ``None``;
        reason: why it failed ("" when it succeeded); work: what it computed;
        latency: its simulated duration [s]; problem: the problem it solved.
    """

    kind: str
    trigger: str
    started: float
    detour: Detour | None
    reason: str
    work: Work
    latency: float
    problem: Problem

    @property
    def ready(self) -> float:
        """When its result is known [s]."""
        return self.started + self.latency
