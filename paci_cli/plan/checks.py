"""A plan's meaning, checked when it is read: a well-formed, sealed plan is not trusted whole.

Anyone can edit a plan and recompute its ``content_sha256``, so the seal proves only that the
file is whole. These checks refuse a plan that would make the robot leave its limits or switch
safety off: inconsistent array lengths, joint values outside the limits, samples that jump
faster than the velocity limits allow, velocities or accelerations above the limits, distances
out of order (emergency <= 0, t <= R), unknown or empty controller sets, gripper widths outside
the gripper's range. :func:`check_against_robot` then compares the plan's copy of the limits
with the robot model's own, so widening them in the plan changes nothing.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from paci_cli.errors import Diagnostic, PlanFileError
from paci_cli.plan.model import Plan, SegmentRef, TrajectoryRef

if TYPE_CHECKING:
    from paci_cli.kin.robot import RobotModel

MAX_SAMPLES = 2_000_000
"""Most trajectory samples (all segments and candidates together) a plan may hold."""
MAX_STEP = 0.1
"""Largest sample step [s] (``paci compile --step`` allows up to this)."""
POSITION_TOL = 1e-6
"""Tolerance on the joint position limits [rad]."""
VELOCITY_TOL = 0.02
"""Relative tolerance on the velocity limits (retiming keeps them within ~0.1 %)."""
ACCELERATION_TOL = 0.05
"""Relative tolerance on the acceleration limits (retiming keeps them within ~0.4 %)."""
JOIN_TOL = 1e-4
"""Largest joint jump [rad] between a segment's end and the next one's start."""


class PlanInvalid(Exception):
    """One broken rule: where in the plan (a dotted path) and what."""

    def __init__(self, where: str, message: str) -> None:
        super().__init__(f"{where}: {message}")
        self.where = where


def _fail(where: str, message: str) -> PlanInvalid:
    return PlanInvalid(where, message)


def _vector(values: Sequence[float], n: int, where: str) -> np.ndarray:
    if len(values) != n:
        raise _fail(where, f"has {len(values)} values, the robot has {n} joints")
    return np.asarray(values, dtype=float)


def _check_robot_ref(plan: Plan) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    robot = plan.robot
    n = len(robot.joint_names)
    if n == 0:
        raise _fail("robot.joint_names", "is empty")
    if len(set(robot.joint_names)) != n:
        raise _fail("robot.joint_names", "names a joint twice")
    lower = _vector(robot.limits.lower, n, "robot.limits.lower")
    upper = _vector(robot.limits.upper, n, "robot.limits.upper")
    velocity = _vector(robot.limits.velocity, n, "robot.limits.velocity")
    acceleration = _vector(robot.limits.acceleration, n, "robot.limits.acceleration")
    if np.any(lower > upper):
        k = int(np.argmax(lower > upper))
        raise _fail("robot.limits", f"joint {robot.joint_names[k]}: lower limit above upper")
    if np.any(velocity <= 0) or np.any(acceleration <= 0):
        raise _fail("robot.limits", "velocity and acceleration limits must be > 0")
    for name in ("velocity_scale", "acceleration_scale"):
        value = getattr(robot, name)
        if not 0 < value <= 1:
            raise _fail(f"robot.{name}", f"{value:g} is outside (0, 1]")
    home = _vector(robot.home, n, "robot.home")
    if np.any(home < lower - POSITION_TOL) or np.any(home > upper + POSITION_TOL):
        raise _fail("robot.home", "lies outside the joint limits")
    g = robot.gripper
    if g is not None and not (
        0 <= g.min_width <= g.initial_width <= g.max_width and g.speed > 0 and g.max_width > 0
    ):
        raise _fail(
            "robot.gripper", "needs 0 <= min_width <= initial_width <= max_width, speed > 0"
        )
    return lower, upper, velocity, acceleration


def _check_behavior(segment: SegmentRef, where: str) -> None:
    from paci_cli.behaviors import BEHAVIORS
    from paci_cli.controllers import CONTROLLERS

    b = segment.behavior
    if b.kind not in BEHAVIORS:
        raise _fail(f"{where}.behavior.kind", f"unknown behaviour {b.kind!r}")
    if not b.controllers:
        raise _fail(f"{where}.behavior.controllers", "is empty")
    for name in b.controllers:
        if name not in CONTROLLERS:
            raise _fail(f"{where}.behavior.controllers", f"unknown controller {name!r}")
        if name not in b.costs:
            raise _fail(f"{where}.behavior.costs", f"no cost for controller {name!r}")
    for name, cost in b.costs.items():
        if min(cost.base, cost.dist, cost.delay) < 0:
            raise _fail(f"{where}.behavior.costs.{name}", "coefficients must be >= 0")
    if b.emergency_distance <= 0:
        raise _fail(
            f"{where}.behavior.emergency_distance",
            f"{b.emergency_distance:g} m must be > 0 (it is what triggers the fail-safe)",
        )
    if b.inflation_radius < 0:
        raise _fail(f"{where}.behavior.inflation_radius", "must be >= 0")
    if b.kind == "human_contact":
        return
    t = b.reaction_distance
    if not b.inflation_radius < t:
        raise _fail(
            f"{where}.behavior",
            f"inflation radius R = {b.inflation_radius:g} m is not below the reaction distance "
            f"t = {t:g} m (d = t - R must be > 0)",
        )
    if not b.emergency_distance < t <= b.alert_distance:
        raise _fail(f"{where}.behavior", "distances must satisfy emergency < t <= alert")


def _check_trajectory(
    trajectory: TrajectoryRef, limits: tuple[np.ndarray, ...], where: str
) -> tuple[np.ndarray, np.ndarray]:
    lower, upper, velocity, acceleration = limits
    n = len(lower)
    step = trajectory.step
    if not 0 < step <= MAX_STEP:
        raise _fail(f"{where}.step", f"{step:g} s is outside (0, {MAX_STEP:g}]")
    count = len(trajectory.t)
    if count == 0:
        raise _fail(f"{where}.t", "has no samples")
    for name in ("q", "qd", "qdd"):
        rows = getattr(trajectory, name)
        if len(rows) != count:
            raise _fail(f"{where}.{name}", f"has {len(rows)} samples, t has {count}")
        for k, row in enumerate(rows):
            if len(row) != n:
                raise _fail(f"{where}.{name}[{k}]", f"has {len(row)} values, not {n}")
    t = np.asarray(trajectory.t)
    if abs(t[0]) > 1e-9 or np.any(np.abs(np.diff(t) - step) > 1e-6 + 1e-6 * step):
        raise _fail(f"{where}.t", f"samples must start at 0 and follow every {step:g} s")
    q = np.asarray(trajectory.q)
    qd = np.asarray(trajectory.qd)
    qdd = np.asarray(trajectory.qdd)
    outside = (q < lower - POSITION_TOL) | (q > upper + POSITION_TOL)
    if outside.any():
        k, j = (int(v[0]) for v in np.nonzero(outside))
        raise _fail(
            f"{where}.q[{k}]",
            f"joint {j + 1} = {q[k, j]:.4f} rad is outside its limits "
            f"[{lower[j]:.4f}, {upper[j]:.4f}] rad",
        )
    if np.any(np.abs(qd) > velocity * (1 + VELOCITY_TOL)):
        k = int(np.nonzero(np.any(np.abs(qd) > velocity * (1 + VELOCITY_TOL), axis=1))[0][0])
        raise _fail(f"{where}.qd[{k}]", "exceeds the joint velocity limits")
    if np.any(np.abs(qdd) > acceleration * (1 + ACCELERATION_TOL)):
        k = int(np.nonzero(np.any(np.abs(qdd) > acceleration * (1 + ACCELERATION_TOL), 1))[0][0])
        raise _fail(f"{where}.qdd[{k}]", "exceeds the joint acceleration limits")
    if count > 1:
        jump = np.abs(np.diff(q, axis=0)) > velocity * step * (1 + VELOCITY_TOL) + 1e-9
        if jump.any():
            k = int(np.nonzero(np.any(jump, axis=1))[0][0])
            raise _fail(
                f"{where}.q[{k + 1}]",
                "jumps from the previous sample faster than the velocity limits allow",
            )
    return q[0], q[-1]


def _check_tool(plan: Plan, segment: SegmentRef, where: str) -> None:
    tool = segment.tool
    if (segment.kind == "tool") != (tool is not None):
        raise _fail(
            f"{where}.tool",
            f"a {segment.kind} segment {'needs' if tool is None else 'has no'} tool action",
        )
    if tool is None or tool.action == "wait":
        return
    g = plan.robot.gripper
    if g is None:
        raise _fail(f"{where}.tool", f"{tool.action} needs a gripper; the robot has none")
    for name in ("width_before", "width_after"):
        width = getattr(tool, name)
        if width is None or not g.min_width - 1e-9 <= width <= g.max_width + 1e-9:
            raise _fail(
                f"{where}.tool.{name}",
                f"{width} m is outside the gripper's range [{g.min_width:g}, {g.max_width:g}] m",
            )


def _samples(plan: Plan) -> int:
    total = 0
    for segment in plan.segments:
        total += len(segment.trajectory.t)
        total += sum(len(c.trajectory.t) for c in segment.candidates if c.trajectory is not None)
    return total


def validate_plan(plan: Plan) -> None:
    """Check a plan's internal consistency and meaning (see the module doc).

    Raises:
        PlanInvalid: the first broken rule.
    """
    limits = _check_robot_ref(plan)
    if not plan.segments:
        raise _fail("segments", "is empty: a plan has at least one segment")
    if _samples(plan) > MAX_SAMPLES:
        raise _fail("segments", f"hold more than {MAX_SAMPLES} trajectory samples")
    ids: set[str] = set()
    previous = np.asarray(plan.robot.home, dtype=float)
    for index, segment in enumerate(plan.segments):
        where = f"segments[{index}]"
        if segment.index != index:
            raise _fail(f"{where}.index", f"is {segment.index}, expected {index}")
        if segment.id in ids or not segment.id:
            raise _fail(f"{where}.id", f"{segment.id!r} is empty or used twice")
        ids.add(segment.id)
        if not math.isfinite(segment.nominal_duration) or segment.nominal_duration < 0:
            raise _fail(f"{where}.nominal_duration", "must be >= 0")
        for name in ("velocity_scale", "acceleration_scale"):
            if not 0 < getattr(segment, name) <= 1:
                raise _fail(f"{where}.{name}", "is outside (0, 1]")
        _check_behavior(segment, where)
        _check_tool(plan, segment, where)
        first, last = _check_trajectory(segment.trajectory, limits, f"{where}.trajectory")
        if np.max(np.abs(first - previous)) > JOIN_TOL:
            raise _fail(
                f"{where}.trajectory.q[0]",
                "does not start where the previous segment (or home) ends: the robot would jump",
            )
        for k, candidate in enumerate(segment.candidates):
            if candidate.trajectory is not None:
                _check_trajectory(candidate.trajectory, limits, f"{where}.candidates[{k}]")
        previous = last


def _close(a: Sequence[float], b: Sequence[float]) -> bool:
    return len(a) == len(b) and bool(np.allclose(a, b, rtol=1e-9, atol=1e-9))


def check_against_robot(plan: Plan, robot: RobotModel, display: str) -> None:
    """Refuse a plan whose copy of the robot (joints, limits, gripper) differs from the model.

    Raises:
        PlanFileError: the plan and the robot model disagree.
    """
    ref = plan.robot
    pairs: list[tuple[str, Any, Any]] = [
        ("joint_names", ref.joint_names, robot.joint_names),
        ("tool_frame", ref.tool_frame, robot.tool_frame),
    ]
    differs = [name for name, a, b in pairs if a != b]
    for name, mine, theirs in (
        ("limits.lower", ref.limits.lower, robot.lower.tolist()),
        ("limits.upper", ref.limits.upper, robot.upper.tolist()),
        ("limits.velocity", ref.limits.velocity, robot.velocity_limits.tolist()),
        ("limits.acceleration", ref.limits.acceleration, robot.acceleration_limits.tolist()),
    ):
        if not _close(mine, theirs):
            differs.append(name)
    g, model_gripper = ref.gripper, robot.gripper
    if (g is None) != (model_gripper is None) or (
        g is not None
        and model_gripper is not None
        and not _close(
            [g.min_width, g.max_width, g.speed],
            [model_gripper.min_width, model_gripper.max_width, model_gripper.speed],
        )
    ):
        differs.append("gripper")
    if differs:
        message = (
            f"the plan's robot.{differs[0]} differs from the robot model '{robot.name}' "
            "(the plan was edited)"
        )
        raise PlanFileError(
            message,
            [Diagnostic(display, 0, 0, "plan-invalid", message, "recompile the task")],
        )
