"""Poses, obstacle shapes and the scene of a task file."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, model_validator
from pydantic_core import PydanticCustomError

from paci_cli.formats.common import (
    AngleVec3,
    Identifier,
    JointVector,
    PositiveFloat,
    Quaternion,
    StrictModel,
    Vec3,
)


class Pose(StrictModel):
    """A position [m] and an orientation, in the robot base frame.

    Give the orientation as ``rpy`` (roll, pitch, yaw about fixed x, y, z, in the file's angle
    unit) or ``quat`` (x, y, z, w); with neither, the orientation is the identity.
    """

    xyz: Vec3
    rpy: AngleVec3 | None = None
    quat: Quaternion | None = None

    @model_validator(mode="after")
    def _one_orientation(self) -> Pose:
        if self.rpy is not None and self.quat is not None:
            raise PydanticCustomError("value", "give either rpy or quat, not both")
        if self.quat is not None and math.sqrt(sum(c * c for c in self.quat)) < 1e-6:
            raise PydanticCustomError("value", "the quaternion has zero length")
        return self

    def quaternion(self) -> tuple[float, float, float, float]:
        """Orientation as a unit quaternion (x, y, z, w)."""
        if self.quat is not None:
            n = math.sqrt(sum(c * c for c in self.quat))
            x, y, z, w = (c / n for c in self.quat)
            return (x, y, z, w)
        r, p, y = self.rpy if self.rpy is not None else (0.0, 0.0, 0.0)
        cr, sr = math.cos(r / 2), math.sin(r / 2)
        cp, sp = math.cos(p / 2), math.sin(p / 2)
        cy, sy = math.cos(y / 2), math.sin(y / 2)
        return (
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy,
        )


IDENTITY_POSE = Pose(xyz=[0.0, 0.0, 0.0])


class Branch(StrictModel):
    """Named IK branch flags of a robot with closed-form IK (the e.DO); unset flags are free.

    ``shoulder``: ``front`` (the wrist centre on the side joint 1 faces) or ``back``;
    ``elbow``: ``up`` (the elbow above the shoulder-wrist line) or ``down``; ``wrist``:
    ``noflip`` (joint 5 >= 0) or ``flip``.
    """

    shoulder: Literal["front", "back"] | None = None
    elbow: Literal["up", "down"] | None = None
    wrist: Literal["noflip", "flip"] | None = None


class Location(Pose):
    """A named tool pose, optionally pinning which IK solution reaches it.

    ``near``: a joint configuration (file's angle unit); the solution nearest to it is taken
    instead of the one nearest to where the arm is. ``branch``: flags the solution must have.
    """

    near: JointVector | None = None
    branch: Branch | None = None


class _Obstacle(StrictModel):
    name: Identifier
    pose: Pose = IDENTITY_POSE


class BoxObstacle(_Obstacle):
    """A box of edge lengths ``size`` [m], centred on its pose."""

    kind: Literal["box"]
    size: Annotated[list[PositiveFloat], Field(min_length=3, max_length=3)]


class CylinderObstacle(_Obstacle):
    """A cylinder along its local z axis: ``radius`` and ``length`` [m], centred on its pose."""

    kind: Literal["cylinder"]
    radius: PositiveFloat
    length: PositiveFloat


class SphereObstacle(_Obstacle):
    """A sphere of ``radius`` [m] at its pose."""

    kind: Literal["sphere"]
    radius: PositiveFloat


class CapsuleObstacle(_Obstacle):
    """A capsule along its local z axis: ``radius`` and cylindrical ``length`` [m], centred."""

    kind: Literal["capsule"]
    radius: PositiveFloat
    length: Annotated[float, Field(ge=0.0, allow_inf_nan=False)]


Obstacle = Annotated[
    BoxObstacle | CylinderObstacle | SphereObstacle | CapsuleObstacle,
    Field(discriminator="kind"),
]


class Scene(StrictModel):
    """Static obstacles and named locations (tool poses the segments refer to)."""

    obstacles: list[Obstacle] = Field(default_factory=list)
    locations: dict[Identifier, Location] = Field(default_factory=dict)
