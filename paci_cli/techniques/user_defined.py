"""User-defined algorithm: start and goal, the path found by a chosen OMPL planner."""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

from paci_cli.spec.targets import Target
from paci_cli.techniques._motion import PlannedMotionSpec
from paci_cli.techniques.base import TargetRef

if TYPE_CHECKING:
    from paci_cli.compile.job import PlannedSegment, SegmentJob


class UserDefinedPlan(PlannedMotionSpec, title="plan: user_defined"):
    """Start and goal (joints, pose or location); the path found by an OMPL planner."""

    technique: Literal["user_defined"]
    goal: Target

    def targets(self) -> list[TargetRef]:
        """The goal."""
        return [TargetRef(("goal",), self.goal)]

    def plan(self, job: SegmentJob) -> PlannedSegment:
        """Straight joint motion if free, else the OMPL planner; shortened, retimed."""
        from paci_cli.compile.motion import finish, free_path

        path = free_path(job, job.start, job.targets[0], ("goal",))
        return finish(job, path, ("goal",))


Spec = UserDefinedPlan
"""The name the registry looks the model up by."""
