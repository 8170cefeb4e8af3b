"""The four safety distances of a segment, one type from task file to plan, loop and sweep."""

from __future__ import annotations

from typing import NamedTuple


class SafetyDistances(NamedTuple):
    """Resolved distances of a segment [m]: reaction t, inflation R, emergency, alert."""

    reaction: float
    inflation: float
    emergency: float
    alert: float

    @property
    def clearance(self) -> float:
        """D = t - R [m] (paper Fig. 10); must be > 0."""
        return self.reaction - self.inflation
