"""Replan: from the stop, plan a new path to the segment's goal around the inflated obstacle."""

from __future__ import annotations

from typing import ClassVar

from paci_cli.controllers.base import Controller, Situation

RETRY_AFTER = 2.0
"""Wait this long [s] after a failed attempt, or a virtual collision, before planning again."""


class Replan(Controller):
    """From the stop, plan to the segment goal around the obstacle inflated by R; follow it."""

    kind: ClassVar[str] = "replan"
    reconnect: ClassVar[bool] = False

    def initialise(self, now: float) -> None:
        """Stop first; plan once at rest."""
        super().initialise(now)
        self.state = "stopping"
        # a controller that failed keeps its retry time when it is activated again
        self.next_attempt = max(now, getattr(self, "next_attempt", now))
        self.inflation = self.segment.distances.inflation
        self.rejoin_time = float("inf")

    @property
    def committed(self) -> bool:
        """Following its own detour."""
        return self.state == "following"

    def update(self, situation: Situation) -> float:
        """Stop, plan around, follow; a virtual collision (closer than R) stops and replans."""
        if self.state == "following":
            # a detour keeps R from the human as sensed when it was planned; later samples move
            # by the sensor noise, so only coming closer than R minus that is a virtual collision
            if situation.distance < self.inflation - self.segment.run.noise_allowance:
                self.segment.emit(
                    "virtual_collision",
                    situation.t,
                    distance=situation.distance,
                    inflation=self.inflation,
                )
                self.state = "stopping"
                self.blocked = True
                self.next_attempt = situation.t + RETRY_AFTER
                return 0.0
            self.blocked = False
            return 1.0
        self.blocked = True
        if not situation.stopped or situation.t < self.next_attempt:
            return 0.0
        detour = self.segment.plan_around(situation, reconnect=self.reconnect)
        if detour is None:
            self.next_attempt = situation.t + RETRY_AFTER
            return 0.0
        self.inflation = detour.inflation
        self.rejoin_time = detour.rejoin_time
        self.state = "following"
        self.blocked = False
        return 1.0
