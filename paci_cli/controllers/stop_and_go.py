"""Stop and go: stop within the reaction distance t, resume the path when clear."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, ClassVar

from paci_cli.controllers.base import Controller, Situation, leading

if TYPE_CHECKING:
    from paci_cli.kin.robot import FloatArray

RESUME_HYSTERESIS = 0.02
"""The path must be this much farther than t [m] before the robot resumes."""

RESUME_DWELL = 0.2
"""And stay so for this long [s]."""


class StopAndGo(Controller):
    """Stop within the reaction distance t; resume the original path when clear (hysteresis)."""

    kind: ClassVar[str] = "stop_and_go"

    def initialise(self, now: float) -> None:
        """Start by following."""
        super().initialise(now)
        self.clear_since: float | None = None

    def threshold(self) -> float:
        """Distance at which this controller stops [m]."""
        return self.segment.distances.reaction

    def update(self, situation: Situation) -> float:
        """Stop at or below the threshold; resume after the hysteresis and dwell."""
        threshold = self.threshold()
        if situation.distance <= threshold:
            self.blocked = True
            self.clear_since = None
        elif self.blocked:
            if situation.distance > threshold + RESUME_HYSTERESIS:
                if self.clear_since is None:
                    self.clear_since = situation.t
                if situation.t - self.clear_since >= RESUME_DWELL:
                    self.blocked = False
            else:
                self.clear_since = None
        return 0.0 if self.blocked else 1.0

    def resting(self, situation: Situation) -> bool:
        """Held for an obstacle, and this cycle neither starts nor ends the resume dwell."""
        if not self.blocked or not self._updates_as(StopAndGo):
            return False
        threshold = self.threshold()
        if situation.distance > threshold + RESUME_HYSTERESIS:
            since = self.clear_since
            return since is not None and not situation.t - since >= RESUME_DWELL
        return self.clear_since is None

    def rests(self, times: FloatArray, distance: float, delays: Sequence[float]) -> int:
        """:meth:`resting`'s comparisons over the cycles at ``times`` [s], vectorised."""
        if type(self).resting is not StopAndGo.resting:
            return super().rests(times, distance, delays)
        if not self.blocked or not self._updates_as(StopAndGo):
            return 0
        if distance > self.threshold() + RESUME_HYSTERESIS:
            since = self.clear_since
            return 0 if since is None else leading(~((times - since) >= RESUME_DWELL))
        return len(times) if self.clear_since is None else 0
