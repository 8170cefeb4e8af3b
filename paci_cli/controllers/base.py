"""The controller lifecycle the segment runner owns: initialise → update per cycle → terminate.

A controller decides the robot's path rate (1: follow the reference, 0: stop) and may replace
the reference (replan, reconnect). It never prints or records: it tells the segment, which
emits events through the run's observers.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar, NamedTuple

if TYPE_CHECKING:
    from paci_cli.run.segment import SegmentRun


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


class Controller:
    """Base of the high-level controllers."""

    kind: ClassVar[str] = ""
    moves: ClassVar[bool] = True
    """False for controllers that keep the robot still (allowed contact, fail-safe)."""

    def __init__(self, segment: SegmentRun) -> None:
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

    def terminate(self, now: float) -> None:
        """Called when another controller takes over (or the segment ends)."""
