"""Replan: from the stop, plan a new path to the segment's goal around the inflated obstacle."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, ClassVar

from paci_cli.controllers.base import Controller, SegmentServices, Situation, leading

if TYPE_CHECKING:
    from paci_cli.kin.robot import FloatArray
    from paci_cli.run.detours import Attempt, Problem


class Replan(Controller):
    """From the stop, plan to the segment goal around the obstacle inflated by R; follow it.

    States: ``stopping`` (stop, then pose a problem at rest), ``planning`` (the attempt's
    simulated latency: the robot stays stopped), ``following`` (the detour). A failed attempt
    waits (backing off) and poses its problem again only once it changed; after
    ``max_failures`` failed attempts in a segment the controller stops trying.
    """

    kind: ClassVar[str] = "replan"
    reconnect: ClassVar[bool] = False

    def __init__(self, segment: SegmentServices) -> None:
        super().__init__(segment)
        self.settings = segment.online_planning
        self.state = "stopping"
        self.failures = 0
        """Consecutive failed attempts in this segment."""
        self.next_attempt = float("-inf")
        self.failed: Problem | None = None
        """The last problem that failed (not posed again until it changes)."""
        self.pending: Attempt | None = None
        self.inflation = segment.distances.inflation
        self.rejoin_time = float("inf")
        self.trigger = "first attempt"

    def initialise(self, now: float) -> None:
        """Stop first; plan once at rest (a failed controller keeps its retry time)."""
        super().initialise(now)
        self.state = "stopping"
        self.pending = None
        self.inflation = self.segment.distances.inflation

    @property
    def committed(self) -> bool:
        """Planning, or following its own detour."""
        return self.state in ("planning", "following")

    def update(self, situation: Situation) -> float:
        """Stop, plan around (taking the attempt's latency), follow; stop on a virtual collision."""
        if self.state == "following":
            # a detour keeps R from the human as sensed when it was planned; later samples move
            # by the sensor noise, so only coming closer than R minus that is a virtual collision
            if situation.distance < self.inflation - self.segment.noise_allowance:
                self.segment.emit(
                    "virtual_collision",
                    situation.t,
                    distance=round(situation.distance, 4),
                    inflation=round(self.inflation, 4),
                )
                self.state = "stopping"
                self.blocked = True
                self.failed = None
                self.trigger = "virtual collision"
                self.next_attempt = situation.t + self._wait(1)
                return 0.0
            self.blocked = False
            return 1.0
        self.blocked = True
        if self.state == "planning":
            return self._finish(situation.t)
        if not situation.stopped or situation.t < self.next_attempt - 1e-9:
            return 0.0
        if self.failures >= self.settings.max_failures:
            return 0.0
        problem = self.segment.problem()
        if self.failed is not None:
            change = self.failed.change(problem, self.segment.noise_allowance)
            if change is None:
                return 0.0
            self.trigger = change
        self.pending = self.segment.attempt(
            situation.t, situation.distance, self.reconnect, self.trigger
        )
        self.state = "planning"
        return self._finish(situation.t)

    def resting(self, situation: Situation) -> bool:
        """Stopped and neither finishing an attempt nor posing a new problem this cycle."""
        if self.state == "following" or not self.blocked or not self._updates_as(Replan):
            return False
        if self.state == "planning":
            attempt = self.pending
            return attempt is None or situation.t < attempt.ready - 1e-9
        if not situation.stopped or situation.t < self.next_attempt - 1e-9:
            return True
        if self.failures >= self.settings.max_failures:
            return True
        if self.failed is None:
            return False
        return self.failed.change(self.segment.problem(), self.segment.noise_allowance) is None

    def rests(self, times: FloatArray, distance: float, delays: Sequence[float]) -> int:
        """:meth:`resting`'s comparisons over the cycles at ``times`` [s], vectorised."""
        if type(self).resting is not Replan.resting:
            return super().rests(times, distance, delays)
        if self.state == "following" or not self.blocked or not self._updates_as(Replan):
            return 0
        if self.state == "planning":
            attempt = self.pending
            return len(times) if attempt is None else leading(times < attempt.ready - 1e-9)
        waiting = times < self.next_attempt - 1e-9
        allowance = self.segment.noise_allowance
        if waiting.all() or self.failures >= self.settings.max_failures:
            return len(times)
        failed = self.failed  # its problem stays the same while the robot is held
        if failed is not None and failed.change(self.segment.problem(), allowance) is None:
            return len(times)
        return leading(waiting)

    def _finish(self, t: float) -> float:
        """Once the pending attempt's latency has passed: follow its detour, or back off."""
        attempt = self.pending
        if attempt is None or t < attempt.ready - 1e-9:
            return 0.0
        self.pending = None
        self.segment.adopt(attempt, t)
        if attempt.detour is None:
            self.failures += 1
            self.failed = attempt.problem
            self.next_attempt = t + self._wait(self.failures)
            self.state = "stopping"
            return 0.0
        self.failures = 0
        self.failed = None
        self.trigger = "first attempt"
        self.inflation = attempt.detour.inflation
        self.rejoin_time = attempt.detour.rejoin_time
        self.state = "following"
        self.blocked = False
        return 1.0

    def _wait(self, failures: int) -> float:
        return self.settings.retry_after(failures)
