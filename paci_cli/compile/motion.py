"""Building blocks the moving techniques share: free-space paths, tool lines, retiming."""

from __future__ import annotations

import time

import numpy as np

from paci_cli.compile.job import PlannedSegment, SegmentFailed, SegmentJob
from paci_cli.kin.cartesian import LineFailed, follow_line
from paci_cli.kin.planning import NoPathFound, PlannerOptions, densify, path_length, plan_joint_path
from paci_cli.kin.retime import RetimeFailed, retime_path
from paci_cli.kin.robot import FloatArray

Loc = tuple[str | int, ...]


def free_path(job: SegmentJob, start: FloatArray, goal: FloatArray, loc: Loc) -> FloatArray:
    """A collision-free joint path start → goal (straight if possible, else the planner)."""
    world = job.world
    options = PlannerOptions(planner=job.planner, time_limit=job.planning_time, seed=job.seed)
    try:
        result = plan_joint_path(
            lambda q: not world.in_collision(q),
            start,
            goal,
            job.robot.lower,
            job.robot.upper,
            options,
        )
    except NoPathFound as exc:
        raise SegmentFailed(
            "no-path",
            str(exc),
            loc,
            "raise planning_time, try another planner, or move the goal away from obstacles",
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


def finish(job: SegmentJob, path: FloatArray, loc: Loc) -> PlannedSegment:
    """Densify, time-parameterise within the limits and sample the whole path."""
    began = time.perf_counter()
    path = densify(path, 0.05)
    try:
        trajectory = retime_path(path, job.velocity_limits, job.acceleration_limits, job.retime)
    except RetimeFailed as exc:
        raise SegmentFailed("retime", str(exc), loc) from None
    straight = float(np.linalg.norm(path[-1] - path[0]))
    stats = job.stats.model_copy(
        update={
            "retiming_s": job.stats.retiming_s + time.perf_counter() - began,
            "path_length": path_length(path),
            "straight_length": straight,
        }
    )
    return PlannedSegment(trajectory, stats)
