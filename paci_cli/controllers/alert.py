"""Alert: the motion goes on unchanged while the run's alarm tells the operator to keep clear."""

from __future__ import annotations

from typing import ClassVar

from paci_cli.controllers.base import Controller, Situation


class Alert(Controller):
    """Keep moving; the alarm sounds while an obstacle is within the alert distance.

    The alarm itself (:mod:`paci_cli.run.alarm`) belongs to the run: it is armed in every
    segment whose behaviour has this controller and follows the separation, so it neither
    stops when stop and go takes over nor toggles at segment boundaries.
    """

    kind: ClassVar[str] = "alert"
    reacts: ClassVar[bool] = False

    def update(self, situation: Situation) -> float:
        """Keep moving."""
        return 1.0
