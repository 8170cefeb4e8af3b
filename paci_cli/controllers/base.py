"""The controller lifecycle the segment runner owns: initialise → update per cycle → terminate.

A controller decides the robot's path rate (1: follow the reference, 0: stop) and may replace
the reference (replan, reconnect). It never prints or records: it tells the segment, which
emits events through the run's observers. What a controller may ask of its segment is the
narrow :class:`SegmentServices` protocol, nothing more.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, ClassVar, NamedTuple, Protocol

import numpy as np

if TYPE_CHECKING:
    from paci_cli.formats.distances import SafetyDistances
    from paci_cli.kin.robot import FloatArray
    from paci_cli.run.detours import Attempt, Problem
    from paci_cli.run.replanning import OnlinePlanning


class Situation(NamedTuple):
    """What every controller sees in a control cycle.

    Attributes:
        t: time [s]; distance: minimum robot-human separation [m] (inf with nobody);
        delay: time stopped by an obstacle in this segment [s]; stopped: the robot is at rest.
    """

    t: float
    distance: float
    delay: float
    stopped: bool


class SegmentServices(Protocol):
    """What a controller may use of the segment it runs in."""

    @property
    def distances(self) -> SafetyDistances:
        """The segment's safety distances [m]."""

    @property
    def online_planning(self) -> OnlinePlanning:
        """The online planner's settings (budget, latency, retry policy)."""

    @property
    def noise_allowance(self) -> float:
        """How much closer than a detour's inflation the sensed human may seem [m]."""

    def emit(self, kind: str, t: float, **fields: Any) -> None:
        """Record an event of this segment."""

    def problem(self) -> Problem:
        """The planning problem as it stands now: the robot's stop and the sensed human."""

    def attempt(self, t: float, distance: float, reconnect: bool, trigger: str) -> Attempt:
        """Compute a way around from the current stop (not yet followed)."""

    def adopt(self, attempt: Attempt, t: float) -> None:
        """Report a finished attempt; a successful one becomes the path followed from now."""


class Controller:
    """Base of the high-level controllers.

    Class attributes a controller module declares, read by the rest of paci (telemetry, docs):
    ``kind`` (its name in task files), ``moves`` (False for controllers that keep the robot
    still) and ``telemetry`` (extra columns it records beside its cost, with units).
    """

    kind: ClassVar[str] = ""
    moves: ClassVar[bool] = True
    """False for controllers that keep the robot still (allowed contact, fail-safe)."""
    reacts: ClassVar[bool] = True
    """False for a controller that moves on whatever the separation (alert): the switching
    logic never hands a robot held for an obstacle to it, so the holding controller resumes by
    its own rule."""
    costed: ClassVar[bool] = True
    """False for controllers outside the cost tables (fail-safe overrides them all)."""
    telemetry: ClassVar[tuple[str, ...]] = ()
    """Names of the per-cycle values :meth:`values` returns, recorded in telemetry.csv."""

    def __init__(self, segment: SegmentServices) -> None:
        self.segment = segment
        self.blocked = False
        """True while this controller holds the robot because of an obstacle."""

    @property
    def committed(self) -> bool:
        """True while the controller executes a path of its own that must not be cut short."""
        return False

    def initialise(self, now: float) -> None:
        """Called when the switching logic activates this controller."""
        self.blocked = False

    def update(self, situation: Situation) -> float:
        """Return the target path rate (0 or 1) for this cycle."""
        raise NotImplementedError

    def resting(self, situation: Situation) -> bool:
        """True when :meth:`update` would return 0 and change nothing in ``situation``.

        The segment then keeps a robot at rest without calling :meth:`update` (the same
        outcome, cheaper). The default promises nothing: a controller that does not override
        this is always updated, and a promise holds only for the ``update`` it was written
        for (see :meth:`_updates_as`): a subclass with its own ``update`` is updated.
        """
        return False

    def rests(self, times: FloatArray, distance: float, delays: Sequence[float]) -> int:
        """How many of the next cycles, from the first, :meth:`resting` holds in.

        The cycles are at ``times`` [s], each with its ``delays`` [s], the robot at rest and
        the separation ``distance`` [m] unchanged; nothing is updated in between (the promise
        of :meth:`resting`), so the held cycles can run at once (:mod:`paci_cli.run.hold`).
        This default asks :meth:`resting` cycle by cycle; a controller may count the same
        comparisons vectorised.
        """
        for i, (t, delay) in enumerate(zip(times.tolist(), delays, strict=True)):
            if not self.resting(Situation(t, distance, delay, True)):
                return i
        return len(times)

    def _updates_as(self, cls: type[Controller]) -> bool:
        """True when this controller's ``update`` is ``cls``'s (its promise then holds)."""
        return type(self).update is cls.update

    def terminate(self, now: float) -> None:
        """Called when another controller takes over (or the segment ends)."""

    def values(self) -> tuple[float, ...]:
        """This cycle's values of the :attr:`telemetry` columns."""
        return ()


def leading(mask: Any) -> int:
    """The number of leading true values of a boolean array [-]."""
    if mask.all():
        return len(mask)
    return int(np.argmin(mask))
