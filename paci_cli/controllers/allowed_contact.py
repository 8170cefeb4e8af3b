"""Allowed contact: during a wait the distance threshold is off until the confirmation."""

from __future__ import annotations

from typing import ClassVar

from paci_cli.controllers.base import Controller, Situation


class AllowedContact(Controller):
    """During a wait, the distance threshold is off until the operator confirms."""

    kind: ClassVar[str] = "allowed_contact"
    moves: ClassVar[bool] = False

    def initialise(self, now: float) -> None:
        """Announce that contact is allowed."""
        super().initialise(now)
        self.segment.emit("contact_enabled", now)

    def update(self, situation: Situation) -> float:
        """The robot stays still."""
        return 0.0

    def resting(self, situation: Situation) -> bool:
        """Always: the robot stays still."""
        return self._updates_as(AllowedContact)

    def terminate(self, now: float) -> None:
        """Safety checks are restored."""
        self.segment.emit("contact_disabled", now)
