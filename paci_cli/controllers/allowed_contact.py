"""Allowed contact: during a wait the distance threshold is off until the confirmation."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, ClassVar

from paci_cli.controllers.base import Controller, Situation

if TYPE_CHECKING:
    from paci_cli.kin.robot import FloatArray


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

    def rests(self, times: FloatArray, distance: float, delays: Sequence[float]) -> int:
        """Every cycle, as :meth:`resting` says."""
        if type(self).resting is not AllowedContact.resting:
            return super().rests(times, distance, delays)
        return len(times) if self._updates_as(AllowedContact) else 0

    def terminate(self, now: float) -> None:
        """Safety checks are restored."""
        self.segment.emit("contact_disabled", now)
