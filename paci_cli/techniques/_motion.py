"""Fields shared by the techniques that move the arm."""

from __future__ import annotations

from pydantic import Field

from paci_cli.spec.common import PlanningBudget, PositiveFloat, Scale
from paci_cli.spec.planners import PlannerName
from paci_cli.spec.targets import AnyTarget, StartTarget
from paci_cli.techniques.base import TechniqueSpec


class MotionSpec(TechniqueSpec):
    """Start, scaling factors and planner choice of a moving segment."""

    start: StartTarget = Field(default="previous")
    velocity_scale: Scale = 1.0
    acceleration_scale: Scale = 1.0

    def start_target(self) -> AnyTarget | None:
        """The explicit start, or ``None`` for ``previous``."""
        return None if isinstance(self.start, str) else self.start


class PlannedMotionSpec(MotionSpec):
    """A motion whose path an OMPL planner finds."""

    planner: PlannerName | None = None
    planning_budget: PlanningBudget | None = None
    """Validity checks the planner may spend [-] (else the task default)."""
    planning_time: PositiveFloat | None = None
    """Wall-clock guard [s] (else the task default)."""
