"""Building blocks the moving techniques share: free-space paths, tool lines, retiming."""

from __future__ import annotations

import time
import weakref

import numpy as np

from paci_cli.kin.cartesian import LineFailed, follow_line
from paci_cli.kin.collision import CollisionWorld
from paci_cli.kin.planning import (
    PLANNING_MARGIN,
    NoPathFound,
    PlannerGuardExceeded,
    PlannerOptions,
    densify,
    padded_check,
    path_length,
    plan_joint_path,
)
from paci_cli.kin.retime import RetimeFailed, retime_path
from paci_cli.kin.robot import FloatArray
from paci_cli.plan.model import TrajectoryRef
from paci_cli.techniques.contract import PlannedSegment, SegmentFailed, SegmentJob

Loc = tuple[str | int, ...]


_PADDED: weakref.WeakKeyDictionary[CollisionWorld, CollisionWorld] = weakref.WeakKeyDictionary()
"""Each compile world with :data:`PLANNING_MARGIN`, built once (not once per motion)."""


def padded_world(world: CollisionWorld) -> CollisionWorld:
    """``world`` with the :data:`PLANNING_MARGIN` clearance: the same obstacles and fingers."""
    padded = _PADDED.get(world)
    if (
        padded is None
        or padded.obstacles != world.obstacles
        or (padded.gripper_width != world.gripper_width and world.gripper_width is None)
    ):
        padded = world.with_margin(PLANNING_MARGIN)
        _PADDED[world] = padded
    elif padded.gripper_width != world.gripper_width and world.gripper_width is not None:
        padded.set_gripper_width(world.gripper_width)
    return padded


def free_path(job: SegmentJob, start: FloatArray, goal: FloatArray, loc: Loc) -> FloatArray:
    """A collision-free joint path start → goal (straight if possible, else the planner).

    Motions keep a clearance margin from obstacles (see :func:`kin.planning.padded_check`).
    """
    options = PlannerOptions(
        planner=job.planner, budget=job.planning_budget, guard=job.planning_time, seed=job.seed
    )
    check = padded_check(job.world, start, goal, padded_world(job.world))
    try:
        result = plan_joint_path(check, start, goal, job.robot.lower, job.robot.upper, options)
    except NoPathFound as exc:
        padded = padded_world(job.world)
        tight = [name for name, q in (("start", start), ("goal", goal)) if padded.in_collision(q)]
        hint = (
            f"the {' and the '.join(tight)} has a link within {PLANNING_MARGIN * 100:g} cm of an "
            "obstacle (the clearance planned motions keep; validate warns planning-margin): "
            "move it away"
            if tight
            else "raise planning_budget, try another planner, or move the goal away from obstacles"
        )
        raise SegmentFailed("no-path", str(exc), loc, hint) from None
    except PlannerGuardExceeded as exc:
        raise SegmentFailed(
            "planner-guard",
            str(exc),
            loc,
            "raise planning_time (the guard), or lower planning_budget",
        ) from None
    s = job.stats
    job.stats = s.model_copy(
        update={
            "planner": result.planner or s.planner,
            "straight_line": result.straight_line,
            "validity_checks": s.validity_checks + result.validity_checks,
            "planning_s": s.planning_s + result.planning_s,
            "shortening_s": s.shortening_s + result.shortening_s,
        }
    )
    return result.path


def line_path(job: SegmentJob, start: FloatArray, goal_q: FloatArray, loc: Loc) -> FloatArray:
    """Joint samples of the straight tool line from FK(start) to FK(goal_q)."""
    began = time.perf_counter()
    goal = job.robot.tool_pose(goal_q)
    try:
        path = follow_line(job.robot, job.world, start, goal)
    except LineFailed as exc:
        code = "line-collision" if exc.reason == "collision" else "line-unreachable"
        raise SegmentFailed(
            code,
            str(exc),
            loc,
            "use `interpolation: joint`, or add a waypoint that avoids the problem",
        ) from None
    finally:
        job.stats = job.stats.model_copy(
            update={"ik_s": job.stats.ik_s + time.perf_counter() - began}
        )
    return path


def _first_collision(job: SegmentJob, q: FloatArray, every: int = 3) -> int | None:
    for k in [*range(0, len(q), every), len(q) - 1]:
        if job.world.in_collision(q[k]):
            return int(k)
    return None


def finish(job: SegmentJob, path: FloatArray, loc: Loc, verify: bool = True) -> PlannedSegment:
    """Densify, time-parameterise within the limits and sample the whole path.

    With ``verify`` (for any path that is not one straight joint motion) the sampled
    trajectory is checked against the scene: the spline through the path's points may cut a
    corner. A hit is retried once on a path densified five times finer.
    """
    began = time.perf_counter()
    straight_joint_line = len(path) == 2
    for step in (0.05, 0.01):
        dense = densify(path, step)
        try:
            trajectory = retime_path(
                dense, job.velocity_limits, job.acceleration_limits, job.retime
            )
        except RetimeFailed as exc:
            raise SegmentFailed("retime", str(exc), loc) from None
        if straight_joint_line or not verify:
            break
        hit = _first_collision(job, trajectory.q)
        if hit is None:
            break
    else:
        contacts = ", ".join(str(c) for c in job.world.contacts(trajectory.q[hit]))
        raise SegmentFailed(
            "retime",
            f"the time-parameterised path cuts a corner into an obstacle ({contacts})",
            loc,
            "add a waypoint, or give the planner more room",
        )
    path = dense
    straight = float(np.linalg.norm(path[-1] - path[0]))
    stats = job.stats.model_copy(
        update={
            "retiming_s": job.stats.retiming_s + time.perf_counter() - began,
            "path_length": path_length(path),
            "straight_length": straight,
        }
    )
    return PlannedSegment(trajectory, stats, gripper_width=job.gripper_width)


def trajectory_ref(planned: PlannedSegment, step: float) -> TrajectoryRef:
    """A planned trajectory as plan-file data (rounded to 1e-9).

    The arrays are checked here (finite, one row per time) so that the model is built
    without validating each of its numbers again.
    """
    tr = planned.trajectory
    arrays = [np.round(a, 9) for a in (tr.t, tr.q, tr.qd, tr.qdd)]
    n = len(arrays[0])
    if not all(np.isfinite(a).all() and len(a) == n for a in arrays) or arrays[1].ndim != 2:
        raise ValueError("a trajectory must be finite, with one configuration per time")
    t, q, qd, qdd = (a.tolist() for a in arrays)
    return TrajectoryRef.model_construct(step=float(step), t=t, q=q, qd=qd, qdd=qdd)
