"""Built-in robot models and the description format they share with user URDF robots.

A robot description names a URDF (and optionally an SRDF that disables collision pairs), the
tool frame, the home configuration, joint acceleration limits (URDF has none) and the gripper.
Loading the kinematics happens in :mod:`paci_cli.kin.robot`; this module imports nothing heavy.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field

from paci_cli.registry import Registry

ROBOTS_DIR = Path(__file__).parent


class GripperDescription(BaseModel):
    """A parallel gripper: opening range [m] and finger speed [m/s]."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    min_width: float = Field(ge=0.0)
    max_width: float = Field(gt=0.0)
    speed: float = Field(gt=0.0)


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
    base_dir: str = "."

    def path(self, name: str) -> Path:
        """Resolve a file named in the description."""
        p = Path(name)
        return p if p.is_absolute() else Path(self.base_dir) / p


def _load_builtin(folder: str) -> RobotDescription:
    import yaml  # local: only on the path that needs it

    data = yaml.safe_load((ROBOTS_DIR / folder / f"{folder}.yaml").read_text(encoding="utf-8"))
    return RobotDescription.model_validate({**data, "base_dir": str(ROBOTS_DIR / folder)})


BUILTIN_ROBOTS: Registry[str] = Registry("robot")
BUILTIN_ROBOTS.register("edo", "edo", "Comau e.DO, 6 axes + parallel gripper (DH of robot.edo)")


def builtin_description(name: str) -> RobotDescription:
    """Return the description of a built-in robot (KeyError if unknown)."""
    return _load_builtin(BUILTIN_ROBOTS.get(name))
