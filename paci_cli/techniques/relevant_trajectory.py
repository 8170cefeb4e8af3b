"""Relevant trajectory: a path given point by point, time-parameterised within the limits."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from paci_cli.spec.targets import Target
from paci_cli.techniques._motion import MotionSpec
from paci_cli.techniques.base import TargetRef


class Spec(MotionSpec):
    """Waypoints in joint or Cartesian space, followed in order (Cartesian legs: straight lines)."""

    technique: Literal["relevant_trajectory"]
    waypoints: Annotated[list[Target], Field(min_length=1)]
    interpolation: Literal["auto", "joint", "cartesian"] = "auto"
    """``auto``: a leg ending at a pose or location is a straight tool line, else joint space."""

    def targets(self) -> list[TargetRef]:
        """The waypoints, in order."""
        return [TargetRef(("waypoints", i), w) for i, w in enumerate(self.waypoints)]
