"""Closed-form inverse kinematics of the e.DO (DH of robot.edo: spherical wrist, no offsets).

With theta_i = q_i + bias_i, the wrist centre is p_w = (X cos t1, X sin t1, d1 - Y) where
X = a2 cos t2 - d4 sin(t2 + t3) and Y = a2 sin t2 + d4 cos(t2 + t3): a planar two-link arm
(a2, d4) in the plane of joint 1. The wrist then satisfies R36 = Rz(t4) Ry(-t5) Rz(t6), a ZYZ
Euler triple. Shoulder (2) × elbow (2) × wrist (2) gives up to eight solutions; each is checked
by forward kinematics before it is returned.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from paci_cli.kin.robot import FloatArray, RobotModel
from paci_cli.robots.edo.model import DH

D1 = DH[0][1]
A2 = DH[1][0]
D4 = DH[3][1]
D6 = DH[5][1]
BIAS = np.array([row[3] for row in DH])


def _rz(t: float) -> FloatArray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rx(t: float) -> FloatArray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


_RX_M90 = _rx(-math.pi / 2)


def _wrap(angle: float) -> float:
    return math.atan2(math.sin(angle), math.cos(angle))


Branch = tuple[float, float, float]
"""Signs (shoulder, elbow, wrist) that pick one of the closed form's eight solutions."""

BRANCHES: tuple[Branch, ...] = tuple(
    (shoulder, elbow, wrist)
    for shoulder in (1.0, -1.0)
    for elbow in (1.0, -1.0)
    for wrist in (1.0, -1.0)
)
"""Every branch, in the order :func:`flange_solutions` lists their solutions."""

_SINGULAR_SIN = 1e-9
"""|sin t5| below which the wrist is singular: only t4 + t6 (or t4 - t6) is defined."""


class BranchSolution(NamedTuple):
    """One branch's joint vector and how far every other branch's solution is from it.

    Attributes:
        q: joint vector [rad] (limits not applied).
        separation: a lower bound on the distance from ``q`` to the solution of any other
            branch for the same pose [rad] (0 near a singularity, where branches meet).
    """

    q: FloatArray
    separation: float


def branch_solution(
    rotation: FloatArray, position: FloatArray, branch: Branch
) -> BranchSolution | None:
    """The joint vector [rad] of one branch placing the flange at the pose (None: out of reach).

    Every other branch differs from it by pi in joint 1 (the other shoulder), by
    min(2 beta, 2 pi - 2 beta) in joint 3 (the other elbow, beta the elbow angle) or by pi in
    joints 4 and 6 (the other wrist), which gives ``separation``.
    """
    shoulder, elbow, wrist_sign = branch
    wrist = position - D6 * rotation[:, 2]
    x, y, z = wrist
    r = math.hypot(x, y)
    t1 = math.atan2(y, x) if shoulder > 0 else math.atan2(-y, -x)
    big_x = shoulder * r
    big_y = D1 - z
    cos_b = (big_x**2 + big_y**2 - A2**2 - D4**2) / (2 * A2 * D4)
    if abs(cos_b) > 1.0 + 1e-12:
        return None
    cos_b = max(-1.0, min(1.0, cos_b))
    beta = elbow * math.acos(cos_b)
    t2 = math.atan2(big_y, big_x) - math.atan2(D4 * math.sin(beta), A2 + D4 * math.cos(beta))
    t3 = beta - math.pi / 2
    r03 = _rz(t1) @ _RX_M90 @ _rz(t2) @ _rz(t3) @ _RX_M90
    r36 = r03.T @ rotation
    sin_b = math.hypot(r36[0, 2], r36[1, 2])
    sb = wrist_sign * sin_b
    b = math.atan2(sb, r36[2, 2])
    if abs(sb) < _SINGULAR_SIN:  # wrist singularity: only t4 + t6 (or t4 - t6) is defined
        t4 = 0.0
        if r36[2, 2] > 0:
            t6 = math.atan2(r36[1, 0], r36[0, 0])
        else:
            t6 = math.atan2(r36[1, 0], -r36[0, 0])
    else:
        t4 = math.atan2(r36[1, 2] / sb, r36[0, 2] / sb)
        t6 = math.atan2(r36[2, 1] / sb, -r36[2, 0] / sb)
    theta = np.array([t1, t2, t3, t4, -b, t6])
    q = np.array([_wrap(v) for v in theta - BIAS])
    elbows = min(2 * abs(beta), 2 * math.pi - 2 * abs(beta))
    separation = 0.0 if abs(sb) < 1e-6 else min(math.pi, elbows)
    return BranchSolution(q, separation * (1.0 - 1e-6))


def flange_solutions(rotation: FloatArray, position: FloatArray) -> list[FloatArray]:
    """Every joint vector [rad] (limits not applied) placing the flange at the given pose."""
    out: list[FloatArray] = []
    for branch in BRANCHES:
        solution = branch_solution(rotation, position, branch)
        if solution is not None:
            out.append(solution.q)
    return out


class EdoIk:
    """Closed-form IK of the e.DO tool frame, verified by FK, within the joint limits."""

    def __init__(self, robot: RobotModel) -> None:
        self.robot = robot
        zero = np.zeros(robot.nq)
        flange = robot.frame_pose(zero, "flange")
        self.tool_in_flange = flange.actInv(robot.tool_pose(zero))
        self.flange_in_tool = self.tool_in_flange.inverse()
        self.data = robot.model.createData()

    def _reaches(self, q: FloatArray, target: Any, tolerance: float) -> bool:
        import pinocchio as pin

        pin.framesForwardKinematics(self.robot.model, self.data, q)
        error = pin.log6(self.data.oMf[self.robot.tool_frame_id].actInv(target)).vector
        return float(np.linalg.norm(error)) < tolerance

    def solve(self, target: Any, tolerance: float = 1e-6) -> list[FloatArray]:
        """Joint vectors within the limits whose tool frame reaches ``target`` (pin.SE3)."""
        flange = target * self.flange_in_tool
        robot = self.robot
        found: list[FloatArray] = []
        for q in flange_solutions(np.asarray(flange.rotation), np.asarray(flange.translation)):
            if not robot.within_limits(q):
                continue
            if self._reaches(q, target, tolerance) and all(
                np.linalg.norm(q - other) > 1e-6 for other in found
            ):
                found.append(q)
        return found

    def branch_of_solution(self, target: Any, q: FloatArray) -> Branch | None:
        """The branch whose closed-form solution for ``target`` is exactly ``q`` (None: none)."""
        flange = target * self.flange_in_tool
        rotation, position = np.asarray(flange.rotation), np.asarray(flange.translation)
        for branch in BRANCHES:
            solution = branch_solution(rotation, position, branch)
            if solution is not None and np.array_equal(solution.q, q):
                return branch
        return None

    def nearest_on_branch(
        self, target: Any, q_ref: FloatArray, branch: Branch, tolerance: float = 1e-6
    ) -> FloatArray | None:
        """The solution :meth:`solve` would list first by distance to ``q_ref``, from one branch.

        Returns the branch's solution when it is within the limits, reaches ``target``, and is
        nearer to ``q_ref`` than half its separation from every other branch (then no other
        solution can be nearer); ``None`` when that is not shown (solve them all instead).
        """
        flange = target * self.flange_in_tool
        solution = branch_solution(
            np.asarray(flange.rotation), np.asarray(flange.translation), branch
        )
        if solution is None:
            return None
        q = solution.q
        if not float(np.linalg.norm(q - q_ref)) < 0.5 * solution.separation:
            return None
        if not self.robot.within_limits(q) or not self._reaches(q, target, tolerance):
            return None
        return q


BRANCH_FLAGS = ("shoulder", "elbow", "wrist")
"""Names of the e.DO's IK branch flags, in the order they are shown."""


def branch_of(q: FloatArray) -> dict[str, str]:
    """The IK branch of an e.DO configuration ``q`` [rad].

    ``shoulder``: ``front`` when the wrist centre lies on the side joint 1 faces, else
    ``back``; ``elbow``: ``up`` when the elbow lies above the line from the shoulder to the
    wrist centre, else ``down``; ``wrist``: ``noflip`` when joint 5 >= 0, else ``flip``.
    """
    theta = np.asarray(q, dtype=float) + BIAS
    t2, t3 = float(theta[1]), float(theta[2])
    reach = A2 * math.cos(t2) - D4 * math.sin(t2 + t3)  # wrist centre along joint 1's heading
    drop = A2 * math.sin(t2) + D4 * math.cos(t2 + t3)  # wrist centre below the shoulder
    above = A2 * (drop * math.cos(t2) - reach * math.sin(t2))  # elbow relative to the line
    front = reach >= 0
    return {
        "shoulder": "front" if front else "back",
        "elbow": "up" if (above > 0) == front else "down",
        "wrist": "noflip" if float(q[4]) >= 0 else "flip",
    }


def branch_text(branch: dict[str, str]) -> str:
    """Branch flags in one short string (``front/up/noflip``)."""
    return "/".join(branch[k] for k in BRANCH_FLAGS if k in branch)
