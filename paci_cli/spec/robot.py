"""From the task's ``robot:`` block to a robot description (built-in or URDF)."""

from __future__ import annotations

from pathlib import Path

from paci_cli.errors import Diagnostic
from paci_cli.robots import (
    BUILTIN_ROBOTS,
    GripperDescription,
    RobotDescription,
    builtin_description,
)
from paci_cli.spec.load import LoadedTask
from paci_cli.spec.task import RobotSpec, UrdfRobot


def describe_robot(loaded: LoadedTask) -> tuple[RobotDescription | None, list[Diagnostic]]:
    """Return the robot description a task names, or the diagnostics why there is none."""
    spec = loaded.task.robot
    if isinstance(spec.model, str):
        if spec.model not in BUILTIN_ROBOTS:
            close = BUILTIN_ROBOTS.suggest(spec.model)
            hint = f"did you mean '{close}'?" if close else None
            hint = hint or "built-in models: " + ", ".join(BUILTIN_ROBOTS.kinds())
            hint += " (or give {urdf: path, tool_frame: ..., acceleration_limits: [...]})"
            return None, [
                loaded.diagnostic(
                    ("robot", "model"), "unknown-robot", f"no built-in robot '{spec.model}'", hint
                )
            ]
        for key, value in (("joints", spec.joints), ("package_dirs", spec.package_dirs)):
            if value:
                return None, [
                    loaded.diagnostic(
                        ("robot", key),
                        "robot-model",
                        f"robot.{key} applies to URDF robots; built-in '{spec.model}' has its own",
                        f"remove robot.{key}, or give robot.model as {{urdf: ...}}",
                    )
                ]
        return builtin_description(spec.model), []
    urdf = spec.model
    problems: list[Diagnostic] = []
    base = loaded.base_dir("robot", "model", "urdf")
    package_dirs = []
    for k, name in enumerate(spec.package_dirs):
        folder = loaded.base_dir("robot", "package_dirs", k) / name
        if not folder.is_dir():
            problems.append(
                loaded.diagnostic(
                    ("robot", "package_dirs", k),
                    "file-not-found",
                    f"robot.package_dirs: no such folder '{name}'",
                    "paths resolve from the folder of the task file that names them",
                )
            )
        package_dirs.append(str(folder.resolve()))
    for key in ("urdf", "srdf"):
        name = getattr(urdf, key)
        if name is not None and not (base / name).is_file():
            problems.append(
                loaded.diagnostic(
                    ("robot", "model", key),
                    "file-not-found",
                    f"robot.model.{key}: no such file '{name}'",
                    "paths resolve from the folder of the task file that names them",
                )
            )
    if problems:
        return None, problems
    return urdf_description(spec, base, package_dirs), []


def urdf_description(spec: RobotSpec, base: Path, package_dirs: list[str]) -> RobotDescription:
    """The description of a URDF robot block (paths already checked, relative to ``base``)."""
    urdf = spec.model
    assert isinstance(urdf, UrdfRobot)  # callers pass URDF robot blocks only (not user input)
    gripper = GripperDescription(**urdf.gripper.model_dump()) if urdf.gripper is not None else None
    return RobotDescription(
        name=urdf.urdf,
        urdf=urdf.urdf,
        srdf=urdf.srdf,
        tool_frame=urdf.tool_frame,
        velocity_limits=list(urdf.velocity_limits) if urdf.velocity_limits else None,
        acceleration_limits=list(urdf.acceleration_limits),
        gripper=gripper,
        joints=list(spec.joints) if spec.joints is not None else None,
        group=urdf.group,
        fixed=dict(urdf.fixed),
        package_dirs=package_dirs,
        collision=urdf.collision,
        base_dir=str(base),
    )
