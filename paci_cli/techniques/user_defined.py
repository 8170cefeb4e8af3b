"""User-defined algorithm: start and goal, the path found by a chosen OMPL planner."""

from __future__ import annotations

from typing import Literal

from paci_cli.spec.targets import Target
from paci_cli.techniques._motion import PlannedMotionSpec
from paci_cli.techniques.base import TargetRef


class Spec(PlannedMotionSpec):
    """Start and goal (joints, pose or location); the path found by an OMPL planner."""

    technique: Literal["user_defined"]
    goal: Target

    def targets(self) -> list[TargetRef]:
        """The goal."""
        return [TargetRef(("goal",), self.goal)]
