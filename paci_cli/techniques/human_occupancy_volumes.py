"""Human occupancy volumes (after Pellegrinelli et al. 2016): least expected execution time."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Literal

from pydantic import Field

from paci_cli.formats.targets import Target
from paci_cli.techniques._motion import PlannedMotionSpec
from paci_cli.techniques.base import TargetRef

if TYPE_CHECKING:
    from paci_cli.techniques.contract import PlannedSegment, SegmentJob


class HumanOccupancyVolumesPlan(PlannedMotionSpec, title="plan: human_occupancy_volumes"):
    """Start, goal and occupancy volumes; picks the path of least expected execution time."""

    technique: Literal["human_occupancy_volumes"]
    goal: Target
    volumes: Annotated[str, Field(min_length=1)]
    """Occupancy volume file, relative to the task file's folder."""
    thresholds: Annotated[list[Annotated[float, Field(ge=0.0, le=1.0)]], Field(min_length=1)] | (
        None
    ) = None
    """Probability thresholds of the candidate paths; ``None``: those of the volume file."""
    sensor_rate: Annotated[float, Field(gt=0.0, le=1000.0)] = 5.0
    """The rate of the sensor the online module will see the operator with [Hz]."""

    def targets(self) -> list[TargetRef]:
        """The goal."""
        return [TargetRef(("goal",), self.goal)]

    def plan(self, job: SegmentJob) -> PlannedSegment:
        """One candidate per threshold; the one of least expected time T + π D wins."""
        from paci_cli.techniques.occupancy_candidates import plan_with_volumes

        return plan_with_volumes(self, job)


Spec = HumanOccupancyVolumesPlan
"""The name the registry looks the model up by."""
