"""All checks of a loaded task, in order; the configurations they resolve are kept for compile."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from paci_cli.errors import Diagnostic, RobotModelError, sort_diagnostics
from paci_cli.robots import RobotDescription
from paci_cli.spec import checks
from paci_cli.spec.load import LoadedTask
from paci_cli.spec.robot import describe_robot
from paci_cli.spec.units import check_angle_units

if TYPE_CHECKING:
    from paci_cli.kin.robot import FloatArray, RobotModel
    from paci_cli.spec.configurations import SegmentConfigurations


@dataclass
class Resolution:
    """The robot and every configuration of a task, as the kinematic checks resolved them."""

    description: RobotDescription
    robot: RobotModel
    home: FloatArray
    segments: list[SegmentConfigurations | None]


def check_task(
    loaded: LoadedTask, kinematics: bool = True
) -> tuple[list[Diagnostic], Resolution | None]:
    """Run the semantic and (with ``kinematics``) kinematic checks of a schema-valid task.

    Returns:
        The sorted diagnostics, and the resolution when the robot model loaded and
        ``kinematics`` was asked for (it may be partial when there are diagnostics).
    """
    problems: list[Diagnostic] = []
    problems += checks.check_ids(loaded)
    problems += checks.check_locations(loaded)
    problems += checks.check_files(loaded)
    problems += checks.check_behaviors(loaded)
    problems += checks.check_distances(loaded)
    problems += check_angle_units(loaded)
    description, robot_problems = describe_robot(loaded)
    problems += robot_problems
    resolution = None
    if description is not None:
        problems += checks.check_gripper(loaded, description)
        if kinematics:
            from paci_cli.kin.robot import load_robot
            from paci_cli.spec.configurations import resolve_configurations
            from paci_cli.spec.safety import check_stopping_distances

            try:
                robot = load_robot(description)
            except RobotModelError as exc:
                problems.append(loaded.diagnostic(("robot", "model"), "robot-model", str(exc)))
            else:
                home, segments, found = resolve_configurations(loaded, robot)
                problems += found
                if not any(p.severity == "error" for p in problems):  # a sound task only
                    problems += check_stopping_distances(loaded, robot, segments)
                resolution = Resolution(description, robot, home, segments)
    return sort_diagnostics(problems), resolution
