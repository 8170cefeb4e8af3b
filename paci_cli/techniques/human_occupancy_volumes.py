"""Human occupancy volumes (after Pellegrinelli et al. 2016): least expected execution time."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Literal

from pydantic import Field

from paci_cli.spec.targets import Target
from paci_cli.techniques._motion import PlannedMotionSpec
from paci_cli.techniques.base import TargetRef

if TYPE_CHECKING:
    from paci_cli.compile.job import PlannedSegment, SegmentJob


class Spec(PlannedMotionSpec):
    """Start, goal and occupancy volumes; picks the path of least expected execution time."""

    technique: Literal["human_occupancy_volumes"]
    goal: Target
    volumes: Annotated[str, Field(min_length=1)]
    """Occupancy volume file, relative to the task file's folder."""
    thresholds: Annotated[list[Annotated[float, Field(ge=0.0, le=1.0)]], Field(min_length=1)] | (
        None
    ) = None
    """Probability thresholds of the candidate paths; ``None``: those of the volume file."""

    def targets(self) -> list[TargetRef]:
        """The goal."""
        return [TargetRef(("goal",), self.goal)]

    def plan(self, job: SegmentJob) -> PlannedSegment:
        """Not available yet: the candidate paths and their expected times (issue 5)."""
        from paci_cli.compile.job import SegmentFailed

        raise SegmentFailed(
            "unsupported",
            "this paci validates human_occupancy_volumes segments but cannot plan them yet",
            (),
            "use technique user_defined for this segment until occupancy planning lands",
        )
