"""Straight tool lines: follow a Cartesian segment with IK, checking continuity and collisions."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from paci_cli.kin.collision import CollisionWorld
from paci_cli.kin.ik import IkFailed, IkOptions, analytic_solver, solve_ik
from paci_cli.kin.ik_edo import Branch
from paci_cli.kin.robot import FloatArray, RobotModel


@dataclass(frozen=True, slots=True)
class LineOptions:
    """Tunables of :func:`follow_line`.

    Attributes:
        position_step: largest tool translation between IK samples [m].
        rotation_step: largest tool rotation between IK samples [rad].
        max_joint_jump: largest joint change between neighbouring samples [rad]; more means
            the IK jumped branches (a singularity or a limit on the way).
    """

    position_step: float = 0.005
    rotation_step: float = 0.035
    max_joint_jump: float = 0.15


class LineFailed(Exception):
    """The straight tool line cannot be followed.

    Attributes:
        fraction: where along the line (0..1) it failed.
        reason: ``unreachable``, ``discontinuous`` or ``collision``.
        detail: a sentence for the user.
    """

    def __init__(self, fraction: float, reason: str, detail: str) -> None:
        super().__init__(f"{detail} at {fraction * 100:.0f} % of the line")
        self.fraction = fraction
        self.reason = reason
        self.detail = detail


def follow_line(
    robot: RobotModel,
    world: CollisionWorld,
    q_start: FloatArray,
    goal: Any,
    options: LineOptions | None = None,
) -> FloatArray:
    """Joint configurations along the straight tool motion from FK(q_start) to ``goal``.

    Positions are interpolated linearly, orientations by SLERP; each sample is solved by IK
    seeded with the previous one only (no random seeds: the arm must not change branch). With
    the closed-form solver, a sample is solved on the previous sample's branch alone when that
    solution is provably the nearest one (see ``EdoIk.nearest_on_branch``); the same
    configurations as solving every branch, for an eighth of the work.

    Returns:
        Configurations (n, dof) [rad], the first equal to ``q_start``.

    Raises:
        LineFailed: a sample is unreachable, the IK jumps, or a sample collides.
    """
    options = options or LineOptions()
    start = robot.tool_pose(q_start)
    delta = start.actInv(goal)
    distance = float(np.linalg.norm(goal.translation - start.translation))
    angle = float(np.linalg.norm(pin.log3(delta.rotation)))
    n = max(1, math.ceil(max(distance / options.position_step, angle / options.rotation_step)))
    local = IkOptions(random_seeds=0, fallback_seeds=0, max_iterations=60)
    twist = pin.log6(delta)
    analytic = analytic_solver(robot)
    branch: Branch | None = None
    q = np.array(q_start, dtype=float)
    out = [q]
    for k in range(1, n + 1):
        fraction = k / n
        pose = start * pin.exp6(twist * fraction)
        pose.translation = start.translation + (goal.translation - start.translation) * fraction
        # on the previous sample's branch when that is provably the nearest solution; else all
        solution = None if branch is None else analytic.nearest_on_branch(pose, q, branch)
        if solution is None:
            try:
                solution = solve_ik(robot, pose, q, local)[0].q
            except IkFailed:
                raise LineFailed(
                    fraction, "unreachable", "the tool line leaves the reachable space"
                ) from None
            if analytic is not None:
                branch = analytic.branch_of_solution(pose, solution)
        if float(np.max(np.abs(solution - q))) > options.max_joint_jump:
            raise LineFailed(
                fraction,
                "discontinuous",
                "the arm cannot follow the tool line continuously (a singularity or joint limit)",
            )
        if world.in_collision(solution):
            contacts = ", ".join(str(c) for c in world.contacts(solution))
            raise LineFailed(fraction, "collision", f"the tool line collides ({contacts})")
        q = solution
        out.append(q)
    return np.array(out)
