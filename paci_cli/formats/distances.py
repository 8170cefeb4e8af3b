"""The four safety distances of a segment, one type from task file to plan, loop and sweep."""

from __future__ import annotations

from typing import NamedTuple, Protocol


class HasDistances(Protocol):
    """A model that holds the four distances as fields (task defaults, a plan's behaviour)."""

    @property
    def reaction_distance(self) -> float:
        """T [m]."""

    @property
    def inflation_radius(self) -> float:
        """R [m]."""

    @property
    def emergency_distance(self) -> float:
        """[m]."""

    @property
    def alert_distance(self) -> float:
        """[m]."""


class SafetyDistances(NamedTuple):
    """Resolved distances of a segment [m]: reaction t, inflation R, emergency, alert."""

    reaction: float
    inflation: float
    emergency: float
    alert: float

    @classmethod
    def of(cls, model: HasDistances) -> SafetyDistances:
        """The distances a model holds as its four fields [m]."""
        return cls(
            model.reaction_distance,
            model.inflation_radius,
            model.emergency_distance,
            model.alert_distance,
        )

    @property
    def clearance(self) -> float:
        """D = t - R [m] (paper Fig. 10); must be > 0."""
        return self.reaction - self.inflation
