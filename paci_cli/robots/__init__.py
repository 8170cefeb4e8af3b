"""Built-in robot models and the description format they share with user URDF robots.

A robot description names a URDF (and optionally an SRDF that disables collision pairs), the
tool frame, the home configuration, joint acceleration limits (URDF has none) and the gripper.
Loading the kinematics happens in :mod:`paci_cli.kin.robot`; this module imports nothing heavy.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal, NamedTuple

from pydantic import BaseModel, ConfigDict, Field

from paci_cli.registry import Registry

ROBOTS_DIR = Path(__file__).parent


class GripperDescription(BaseModel):
    """A parallel gripper: opening range [m], finger speed [m/s] and the joints it drives.

    Attributes:
        min_width, max_width: opening range [m].
        speed: rate the opening changes at [m/s].
        joints: URDF finger joints the width drives (joints that mimic them follow); each is
            set to ``joint_offset + joint_per_width * width``. Empty for a gripper the URDF does
            not model (its width is still planned and timed).
        joint_per_width: joint value per metre of opening ([m/m] or [rad/m]).
        joint_offset: joint value at width 0 ([m] or [rad]).
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    min_width: float = Field(ge=0.0)
    max_width: float = Field(gt=0.0)
    speed: float = Field(gt=0.0)
    joints: list[str] = Field(default_factory=list)
    joint_per_width: float = 0.5
    joint_offset: float = 0.0

    def joint_value(self, width: float) -> float:
        """The finger joints' value at opening ``width`` [m]."""
        return self.joint_offset + self.joint_per_width * width


class RobotDescription(BaseModel):
    """Everything paci needs to know about a robot besides its URDF.

    Attributes:
        name: model name.
        urdf: path of the URDF file (absolute, or relative to ``base_dir``).
        srdf: optional SRDF whose ``disable_collisions`` entries remove self-collision pairs.
        tool_frame: frame whose pose targets refer to.
        home: home configuration [rad]; ``None`` means all zeros.
        velocity_limits: overrides the URDF's joint velocity limits [rad/s] when given.
        acceleration_limits: joint acceleration limits [rad/s^2].
        gripper: the gripper, or ``None`` for a robot without one.
        analytic_ik: name of a closed-form IK solver for this robot (``edo``), or ``None``
            for the numerical one.
        joints: the planning group, by joint name; ``None``: the SRDF ``group``, else every
            movable joint that is neither a gripper joint nor a mimic joint. Every other joint
            is fixed (at ``fixed`` or 0) or driven by the gripper.
        group: SRDF group naming the planning joints (when ``joints`` is not given).
        fixed: values [rad or m] of joints held still (outside the group, not the gripper's).
        package_dirs: folders (relative to ``base_dir``) that ``package://`` meshes resolve from
            first (then ``$PACI_PACKAGE_PATH``, ``$ROS_PACKAGE_PATH``, the URDF's folders).
        collision: ``convex``: every collision mesh replaced by its convex hull (fast,
            conservative); ``mesh``: the triangles as they are.
        base_dir: folder that relative paths resolve from.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    name: str
    urdf: str
    srdf: str | None = None
    tool_frame: str
    home: list[float] | None = None
    velocity_limits: list[float] | None = None
    acceleration_limits: list[float]
    gripper: GripperDescription | None = None
    analytic_ik: str | None = None
    joints: list[str] | None = None
    group: str | None = None
    fixed: dict[str, float] = Field(default_factory=dict)
    package_dirs: list[str] = Field(default_factory=list)
    collision: Literal["convex", "mesh"] = "convex"
    base_dir: str = "."

    def path(self, name: str) -> Path:
        """Resolve a file named in the description."""
        p = Path(name)
        return p if p.is_absolute() else Path(self.base_dir) / p


def _load_builtin(folder: str) -> RobotDescription:
    import yaml  # local: only on the path that needs it

    text = (ROBOTS_DIR / folder / f"{folder}.yaml").read_text(encoding="utf-8")
    data = yaml.load(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))  # libyaml
    return RobotDescription.model_validate({**data, "base_dir": str(ROBOTS_DIR / folder)})


BUILTIN_ROBOTS: Registry[str] = Registry("robot")
BUILTIN_ROBOTS.register("edo", "edo", "Comau e.DO, 6 axes + parallel gripper (DH of robot.edo)")
BUILTIN_ROBOTS.register(
    "panda", "panda", "Franka Emika Panda, 7 axes + Franka Hand (example-robot-data, meshes)"
)
BUILTIN_ROBOTS.register(
    "ur5", "ur5", "Universal Robots UR5, 6 axes, joint-limited (example-robot-data, meshes)"
)


def builtin_description(name: str) -> RobotDescription:
    """Return the description of a built-in robot (KeyError if unknown)."""
    return _load_builtin(BUILTIN_ROBOTS.get(name))


class RobotSummary(NamedTuple):
    """What a user picking a built-in robot needs to know (no kinematics loaded).

    Attributes:
        name: the ``robot.model`` value; doc: one line.
        joint_names: the planning joints, in configuration order; the count is their length.
        home: home configuration [rad].
        gripper: the gripper model, or ``None``.
    """

    name: str
    doc: str
    joint_names: list[str]
    home: list[float]
    gripper: GripperDescription | None


def builtin_robots() -> list[RobotSummary]:
    """Every shipped robot with its joint names, home and gripper (for ``paci new``)."""
    out = []
    for entry in BUILTIN_ROBOTS:
        d = builtin_description(entry.kind)
        joints = list(d.joints or [])
        home = list(d.home) if d.home is not None else [0.0] * len(joints)
        out.append(RobotSummary(entry.kind, entry.doc, joints, home, d.gripper))
    return out
