"""Tool operation: open or close the gripper to a width, or wait for the operator."""

from __future__ import annotations

from typing import ClassVar, Literal

from pydantic import Field, model_validator
from pydantic_core import PydanticCustomError

from paci_cli.techniques.base import TechniqueSpec


class Spec(TechniqueSpec):
    """Open/close the gripper to ``width`` [m], or ``wait`` for the operator's confirmation."""

    technique: Literal["tool_operation"]
    action: Literal["open", "close", "wait"]
    width: float | None = Field(default=None, allow_inf_nan=False)
    """Target opening [m] for open/close."""
    message: str | None = None
    """Shown to the operator during a wait."""
    moves: ClassVar[bool] = False

    @model_validator(mode="after")
    def _width_matches_action(self) -> Spec:
        if self.action == "wait" and self.width is not None:
            raise PydanticCustomError("value", "a wait takes no width")
        if self.action != "wait" and self.width is None:
            raise PydanticCustomError(
                "missing-field", "{action} needs a width [m]", {"action": self.action}
            )
        return self
