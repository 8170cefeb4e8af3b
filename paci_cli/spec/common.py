"""Shared pieces of the task-file models: the strict base model, units, angle conversion."""

from __future__ import annotations

import math
from typing import Annotated, Any

from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    ValidationInfo,
)

ANGLE_SCALE_KEY = "angle_scale"
"""Validation-context key: factor from the file's angle unit to radians."""


class StrictModel(BaseModel):
    """Base of every task-file model: unknown fields rejected, no NaN/inf, immutable."""

    model_config = ConfigDict(
        extra="forbid",
        frozen=True,
        strict=True,
        allow_inf_nan=False,
        validate_default=False,
    )


def _to_radians(value: Any, info: ValidationInfo) -> Any:
    scale = (info.context or {}).get(ANGLE_SCALE_KEY, 1.0)
    if scale == 1.0:
        return value
    if isinstance(value, list):
        return [v * scale for v in value]
    return value * scale


FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
PositiveFloat = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]
PlanningBudget = Annotated[int, Field(ge=1, le=10_000_000)]
"""A planner's budget in validity checks [-]."""
Scale = Annotated[float, Field(gt=0.0, le=1.0, allow_inf_nan=False)]
"""A scaling factor in (0, 1]."""

Vec3 = Annotated[list[FiniteFloat], Field(min_length=3, max_length=3)]
"""Three coordinates [m]."""

AngleVec3 = Annotated[
    list[FiniteFloat], Field(min_length=3, max_length=3), AfterValidator(_to_radians)
]
"""Three angles, written in the file's angle unit, held in radians."""

JointVector = Annotated[list[FiniteFloat], Field(min_length=1), AfterValidator(_to_radians)]
"""Joint values, written in the file's angle unit, held in radians."""

Quaternion = Annotated[list[FiniteFloat], Field(min_length=4, max_length=4)]
"""Orientation as x, y, z, w."""

Identifier = Annotated[str, Field(min_length=1, max_length=64, pattern=r"^[A-Za-z0-9_.\-]+$")]
"""A name made of letters, digits, ``_``, ``.`` and ``-``."""


def format_angle(value_rad: float, scale: float) -> str:
    """Show an angle [rad] in the file's unit (``scale`` = radians per file unit)."""
    if math.isclose(scale, math.pi / 180.0):
        return f"{math.degrees(value_rad):.4g} deg"
    return f"{value_rad:.4g} rad"
