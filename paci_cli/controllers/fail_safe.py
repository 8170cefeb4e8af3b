"""Fail-safe: stop within the limits and end the run; nothing moves afterwards."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, ClassVar

from paci_cli.controllers.base import Controller, Situation

if TYPE_CHECKING:
    from paci_cli.kin.robot import FloatArray


class FailSafe(Controller):
    """On an emergency: stop within the limits, end the run; nothing moves afterwards."""

    kind: ClassVar[str] = "fail_safe"
    moves: ClassVar[bool] = False
    costed: ClassVar[bool] = False

    def update(self, situation: Situation) -> float:
        """Always stop."""
        return 0.0

    def resting(self, situation: Situation) -> bool:
        """Always: nothing moves."""
        return self._updates_as(FailSafe)

    def rests(self, times: FloatArray, distance: float, delays: Sequence[float]) -> int:
        """Every cycle, as :meth:`resting` says."""
        if type(self).resting is not FailSafe.resting:
            return super().rests(times, distance, delays)
        return len(times) if self._updates_as(FailSafe) else 0
