"""Where a segment starts, goes and passes: joints, a pose, a named location, or ``previous``."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Discriminator, Field, Tag

from paci_cli.formats.common import Identifier, JointVector, StrictModel, Vec3
from paci_cli.formats.geometry import Branch, Pose


class JointTarget(StrictModel):
    """A configuration in joint space (file's angle unit)."""

    joints: JointVector


class PoseTarget(StrictModel):
    """A tool pose in the robot base frame; solved by inverse kinematics.

    ``near`` and ``branch`` pin the IK solution as for a location (see ``Location``).
    """

    pose: Pose
    near: JointVector | None = None
    branch: Branch | None = None


class LocationTarget(StrictModel):
    """A named location of the scene, shifted by ``offset`` [m] in the base frame."""

    location: Identifier
    offset: Vec3 = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    near: JointVector | None = None
    """Overrides the location's ``near``."""
    branch: Branch | None = None
    """Overrides the location's ``branch``."""


def _target_tag(value: Any) -> str | None:
    if isinstance(value, str):
        return "previous" if value == "previous" else None
    if isinstance(value, dict):
        for key in ("joints", "pose", "location"):
            if key in value:
                return key
        return None
    if isinstance(value, JointTarget | PoseTarget | LocationTarget):
        return {JointTarget: "joints", PoseTarget: "pose", LocationTarget: "location"}[type(value)]
    return None


_TARGET_ERROR = dict(
    custom_error_type="target",
    custom_error_message=(
        "expected {joints: [...]}, {pose: {xyz: [...], rpy: [...]}} or {location: NAME}"
    ),
)

Target = Annotated[
    Annotated[JointTarget, Tag("joints")]
    | Annotated[PoseTarget, Tag("pose")]
    | Annotated[LocationTarget, Tag("location")],
    Discriminator(_target_tag, **_TARGET_ERROR),
]
"""A goal or waypoint."""

StartTarget = Annotated[
    Annotated[Literal["previous"], Tag("previous")]
    | Annotated[JointTarget, Tag("joints")]
    | Annotated[PoseTarget, Tag("pose")]
    | Annotated[LocationTarget, Tag("location")],
    Discriminator(_target_tag, **_TARGET_ERROR),
]
"""A start: ``previous`` (where the previous segment ended) or a target."""

AnyTarget = JointTarget | PoseTarget | LocationTarget
