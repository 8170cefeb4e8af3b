"""The robot questions: a registered robot or a URDF file, and the robot's own joint names."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

MAX_URDF_BYTES = 16 << 20
"""Largest URDF file the wizard reads [bytes]."""

URDF = "urdf"
"""The robot answer that asks for a URDF file."""


@dataclass
class UrdfAnswers:
    """What is known of a URDF robot while its questions are asked.

    Attributes:
        path: the URDF as answered (relative to the task's folder).
        links: its link names, in file order (tool frame candidates).
        movable: names of its movable joints that no other joint drives (mimic).
    """

    path: str
    links: list[str] = field(default_factory=list)
    movable: list[str] = field(default_factory=list)


def robot_choices() -> list[str]:
    """The registered robots, then ``urdf``."""
    from paci_cli.robots import BUILTIN_ROBOTS

    return [*BUILTIN_ROBOTS.kinds(), URDF]


def read_urdf(folder: Path, answer: str) -> UrdfAnswers | str:
    """The links and movable joints of a URDF file, or why it cannot be used."""
    from xml.etree import ElementTree

    from paci_cli.formats.yaml_loader import YamlLoadError, read_text_file

    if not answer.strip():
        return "the path of a URDF file"
    try:
        text = read_text_file(folder / answer, answer, MAX_URDF_BYTES)
    except YamlLoadError as exc:
        return exc.diagnostics[0].message
    except (OSError, ValueError) as exc:
        return f"cannot read {answer!r}: {exc}"
    try:
        root = ElementTree.fromstring(text)
    except ElementTree.ParseError as exc:
        return f"{answer} is not XML: {exc}"
    if root.tag != "robot":
        return f"{answer} is not a URDF: its root element is <{root.tag}>, not <robot>"
    links = [str(link.get("name")) for link in root.findall("link") if link.get("name")]
    movable = [
        str(joint.get("name"))
        for joint in root.findall("joint")
        if joint.get("type") in ("revolute", "prismatic", "continuous")
        and joint.find("mimic") is None
    ]
    if not links or not movable:
        return f"{answer} has no links or no movable joints"
    return UrdfAnswers(answer, links, movable)


def urdf_model(urdf: UrdfAnswers, tool_frame: str, acceleration: float) -> dict[str, Any]:
    """The ``robot.model`` block of a URDF robot (acceleration in the file's angle unit)."""
    return {
        "urdf": urdf.path,
        "tool_frame": tool_frame,
        "acceleration_limits": [acceleration] * len(urdf.movable),
    }


def joint_names(robot: dict[str, Any], folder: Path, deg: bool) -> list[str] | str:
    """The planning joints of the task's robot, in configuration order, or why unknown."""
    from paci_cli.errors import UserError
    from paci_cli.robots import BUILTIN_ROBOTS, builtin_description

    model = robot.get("model", "edo")
    if isinstance(model, str):
        if model not in BUILTIN_ROBOTS:
            return f"no registered robot {model!r}"
        description = builtin_description(model)
    elif isinstance(model, dict):
        # the same description the validator builds: gripper, planning joints, package folders
        from pydantic import ValidationError

        from paci_cli.spec.robot import urdf_description
        from paci_cli.spec.task import RobotSpec

        scale = math.pi / 180.0 if deg else 1.0
        block = dict(robot)
        urdf = dict(model)
        for key in ("acceleration_limits", "velocity_limits"):
            if urdf.get(key) is not None:
                urdf[key] = [float(a) * scale for a in urdf[key]]
        block["model"] = urdf
        block.pop("home", None)
        try:
            spec = RobotSpec.model_validate(block)
        except (ValidationError, ValueError, TypeError) as exc:
            return f"the robot block is not usable: {exc}"
        dirs = [str((folder / d).resolve()) for d in spec.package_dirs]
        description = urdf_description(spec, folder, dirs)
    else:
        return "the robot block is not usable"
    from paci_cli.kin.robot import load_robot

    try:
        return list(load_robot(description).joint_names)
    except UserError as exc:
        return "; ".join(d.message for d in exc.diagnostics) or str(exc)
    except (OSError, ValueError, RuntimeError) as exc:
        return f"the robot cannot be loaded: {exc}"
