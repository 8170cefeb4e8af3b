"""Alert: an alarm while an obstacle is within the alert distance; the motion is unchanged."""

from __future__ import annotations

from typing import ClassVar

from paci_cli.controllers.base import Controller, Situation


class Alert(Controller):
    """Sound an alarm while an obstacle is within the alert distance; motion unchanged."""

    kind: ClassVar[str] = "alert"

    def initialise(self, now: float) -> None:
        """Start silent."""
        super().initialise(now)
        self.sounding = False

    def update(self, situation: Situation) -> float:
        """Keep moving; switch the alarm on and off with the distance."""
        near = situation.distance <= self.segment.distances.alert
        if near != self.sounding:
            self.sounding = near
            self.segment.set_alert(near, situation.t, situation.distance)
        return 1.0

    def terminate(self, now: float) -> None:
        """Silence the alarm."""
        if self.sounding:
            self.sounding = False
            self.segment.set_alert(False, now, float("inf"))
