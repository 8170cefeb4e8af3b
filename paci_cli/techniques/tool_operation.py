"""Tool operation: open or close the gripper to a width, or wait for the operator."""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar, Literal

from pydantic import Field, model_validator
from pydantic_core import PydanticCustomError

from paci_cli.techniques.base import TechniqueSpec

if TYPE_CHECKING:
    from paci_cli.compile.job import PlannedSegment, SegmentJob


class ToolOperationPlan(TechniqueSpec, title="plan: tool_operation"):
    """Open/close the gripper to ``width`` [m], or ``wait`` for the operator's confirmation."""

    technique: Literal["tool_operation"]
    action: Literal["open", "close", "wait"]
    width: float | None = Field(default=None, allow_inf_nan=False)
    """Target opening [m] for open/close."""
    message: str | None = None
    """Shown to the operator during a wait."""
    moves: ClassVar[bool] = False

    @model_validator(mode="after")
    def _width_matches_action(self) -> ToolOperationPlan:
        if self.action == "wait" and self.width is not None:
            raise PydanticCustomError("value", "a wait takes no width")
        if self.action != "wait" and self.width is None:
            raise PydanticCustomError(
                "missing-field", "{action} needs a width [m]", {"action": self.action}
            )
        return self

    def plan(self, job: SegmentJob) -> PlannedSegment:
        """The arm holds still; open/close lasts |width change| / finger speed."""
        from paci_cli.compile.job import PlannedSegment, SegmentFailed
        from paci_cli.kin.retime import hold
        from paci_cli.plan.model import ToolRef

        step = job.retime.step
        if self.action == "wait":
            tool = ToolRef(action="wait", message=self.message)
            return PlannedSegment(hold(job.start, 0.0, step), job.stats, tool, job.gripper_width)
        gripper = job.robot.gripper
        if gripper is None or self.width is None:
            raise SegmentFailed("no-gripper", f"no gripper to {self.action}", ("action",))
        before = job.gripper_width if job.gripper_width is not None else gripper.max_width
        duration = abs(self.width - before) / gripper.speed
        tool = ToolRef(action=self.action, width_before=before, width_after=self.width)
        return PlannedSegment(hold(job.start, duration, step), job.stats, tool, self.width)


Spec = ToolOperationPlan
"""The name the registry looks the model up by."""
