"""Relevant trajectory: a path given point by point, time-parameterised within the limits."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Literal

from pydantic import Field

from paci_cli.spec.targets import JointTarget, Target
from paci_cli.techniques._motion import MotionSpec
from paci_cli.techniques.base import TargetRef

if TYPE_CHECKING:
    from paci_cli.compile.job import PlannedSegment, SegmentJob


class RelevantTrajectoryPlan(MotionSpec, title="plan: relevant_trajectory"):
    """Waypoints in joint or Cartesian space, followed in order (Cartesian legs: straight lines)."""

    technique: Literal["relevant_trajectory"]
    waypoints: Annotated[list[Target], Field(min_length=1)]
    interpolation: Literal["auto", "joint", "cartesian"] = "auto"
    """``auto``: a leg ending at a pose or location is a straight tool line, else joint space."""

    def targets(self) -> list[TargetRef]:
        """The waypoints, in order."""
        return [TargetRef(("waypoints", i), w) for i, w in enumerate(self.waypoints)]

    def plan(self, job: SegmentJob) -> PlannedSegment:
        """Each leg a straight tool line or a straight joint motion; then one retiming."""
        import numpy as np

        from paci_cli.compile.job import SegmentFailed
        from paci_cli.compile.motion import finish, line_path
        from paci_cli.kin.planning import motion_free

        current = job.start
        pieces = [current[None, :]]
        for ref, q in zip(self.targets(), job.targets, strict=True):
            cartesian = self.interpolation == "cartesian" or (
                self.interpolation == "auto" and not isinstance(ref.target, JointTarget)
            )
            if cartesian:
                leg = line_path(job, current, q, ref.path)
            else:
                free = motion_free(lambda x: not job.world.in_collision(x), current, q, 0.02)
                if not free:
                    raise SegmentFailed(
                        "line-collision",
                        "the straight joint motion to this waypoint collides",
                        ref.path,
                        "add a waypoint around the obstacle, or use technique user_defined",
                    )
                leg = np.array([current, q])
            pieces.append(leg[1:])
            current = leg[-1]
        return finish(job, np.concatenate(pieces), ("waypoints",))


Spec = RelevantTrajectoryPlan
"""The name the registry looks the model up by."""
