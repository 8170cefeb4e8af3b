"""Fail-safe: stop within the limits and end the run; nothing moves afterwards."""

from __future__ import annotations

from typing import ClassVar

from paci_cli.controllers.base import Controller, Situation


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
