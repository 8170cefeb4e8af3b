"""The robot a plan was compiled for, loaded and checked against the plan."""

from __future__ import annotations

from typing import TYPE_CHECKING

from paci_cli.errors import Diagnostic, PlanFileError, RobotModelError

if TYPE_CHECKING:
    from paci_cli.kin.robot import RobotModel
    from paci_cli.plan.model import Plan


def robot_for_plan(plan: Plan, display: str) -> RobotModel:
    """Load the robot a plan was compiled for; refuse it if the model changed since.

    Args:
        plan: a plan read by :func:`paci_cli.plan.io.read_plan`.
        display: the plan file's name in diagnostics.

    Raises:
        PlanFileError: the robot cannot be loaded, or it is not the plan's robot.
    """
    from paci_cli.kin.robot import load_robot
    from paci_cli.plan.checks import check_against_robot
    from paci_cli.plan.io import check_robot
    from paci_cli.robots import RobotDescription

    try:
        robot = load_robot(RobotDescription.model_validate(plan.robot.description))
    except RobotModelError as exc:
        raise PlanFileError(str(exc), [Diagnostic(display, 0, 0, "plan-file", str(exc))]) from None
    check_robot(plan, robot.name, robot.sha256, display)
    check_against_robot(plan, robot, display)  # the plan's copy of the limits is not trusted
    return robot
