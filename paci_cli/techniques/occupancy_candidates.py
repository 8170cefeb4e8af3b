"""Planning with human occupancy volumes: candidates per threshold, least expected time.

For each threshold (from "avoid every volume" to "ignore the volumes") the segment is planned
with the cells of at least that probability as obstacles. Candidate k gets its nominal duration
T_k from the real retiming, an interference probability π_k over the cells its robot sweeps,
and an expected delay D_k; the least T_k + π_k D_k is kept (docs/hov.md states the models).
"""

from __future__ import annotations

import numpy as np

from paci_cli.human.occupancy import Occupancy, VolumeFileError, load_volumes
from paci_cli.kin.collision import CollisionWorld, ObstacleShape
from paci_cli.kin.robot import FloatArray, RobotModel
from paci_cli.plan.model import CandidateRef
from paci_cli.techniques.contract import PlannedSegment, SegmentFailed, SegmentJob
from paci_cli.techniques.services import finish, free_path, trajectory_ref


def swept_cells(
    robot: RobotModel, q: FloatArray, occupancy: Occupancy, reach: float = 0.0, every: int = 3
) -> np.ndarray:
    """Indices of the cells within ``reach`` [m] of the robot's geometry along ``q``.

    With the reaction distance as ``reach``, these are the cells where the operator would
    stop the robot.
    """
    if occupancy.count == 0:
        return np.zeros(0, dtype=int)
    world = CollisionWorld(robot, _obstacles(occupancy, 0.0), margin=reach)
    hit: set[int] = set()
    for config in [*q[::every], q[-1]]:
        if world.in_collision(config):
            for contact in world.contacts(config):
                for name in (contact.first, contact.second):
                    if name.startswith("hov:"):
                        hit.add(int(name[4:]))
    return np.array(sorted(hit), dtype=int)


def interference(p: np.ndarray) -> tuple[float, float, float]:
    """(estimate, lower, upper) of the probability of meeting the operator on a path.

    Estimate: 1 - Π(1 - p_v), the cells independent. Lower bound: max p_v (the likeliest cell
    alone). Upper bound: min(1, Σ p_v) (union bound).
    """
    if len(p) == 0:
        return 0.0, 0.0, 0.0
    estimate = float(1.0 - np.prod(1.0 - p))
    return estimate, float(np.max(p)), float(min(1.0, np.sum(p)))


def _obstacles(occupancy: Occupancy, threshold: float, grow: float = 0.0) -> list[ObstacleShape]:
    shapes = []
    for k in occupancy.above(threshold):
        lo, hi = occupancy.lows[k] - grow, occupancy.highs[k] + grow
        centre = (lo + hi) / 2.0
        shapes.append(
            ObstacleShape(
                f"hov:{k}",
                "box",
                tuple(float(v) for v in hi - lo),
                (float(centre[0]), float(centre[1]), float(centre[2])),
            )
        )
    return shapes


def plan_with_volumes(spec: object, job: SegmentJob) -> PlannedSegment:
    """Plan every candidate, keep the one of least expected execution time."""
    path = job.loaded.base_dir("segments", job.index, "plan", "volumes") / spec.volumes  # type: ignore[attr-defined]
    try:
        occupancy = load_volumes(path, str(path))
    except VolumeFileError as exc:
        first = exc.diagnostics[0]
        raise SegmentFailed("value", f"occupancy file: {first.message}", ("volumes",)) from None
    levels: list[float | None] = sorted(spec.thresholds or occupancy.thresholds)  # type: ignore[attr-defined]
    levels.append(None)
    base_world = job.world
    goal = job.targets[0]
    results: list[tuple[CandidateRef, PlannedSegment | None]] = []
    stop_time = float(np.max(job.velocity_limits / job.acceleration_limits))
    task = job.loaded.task
    reaction = task.segments[job.index].behavior.distances(task.defaults.distances).reaction
    for level in levels:
        world = (
            base_world
            if level is None
            else CollisionWorld(
                job.robot, [*base_world.obstacles, *_obstacles(occupancy, level, grow=reaction)]
            )
        )
        job.world = world
        try:
            if world.in_collision(job.start) or world.in_collision(goal):
                raise SegmentFailed("no-path", "the start or the goal lies in these volumes")
            planned = finish(job, free_path(job, job.start, goal, ("goal",)), ("goal",))
        except SegmentFailed as exc:
            results.append(
                (CandidateRef(threshold=level, feasible=False, reason=exc.message), None)
            )
            continue
        finally:
            job.world = base_world
        cells = swept_cells(job.robot, planned.trajectory.q, occupancy, reach=reaction)
        pi, low, high = interference(occupancy.probability[cells])
        weights = occupancy.probability[cells]
        dwell = (
            float(np.average(occupancy.dwell[cells], weights=weights)) if weights.sum() > 0 else 0.0
        )
        delay = dwell + 2.0 * stop_time  # the operator's stay, plus stopping and restarting
        duration = planned.trajectory.duration
        results.append(
            (
                CandidateRef(
                    threshold=level,
                    feasible=True,
                    duration=round(duration, 4),
                    interference=round(pi, 6),
                    pi_lower=round(low, 6),
                    pi_upper=round(high, 6),
                    delay=round(delay, 4),
                    expected=round(duration + pi * delay, 4),
                    path_length=round(planned.stats.path_length, 4),
                    trajectory=trajectory_ref(planned, job.retime.step),
                ),
                planned,
            )
        )
    feasible = [(c, p) for c, p in results if p is not None]
    if not feasible:
        raise SegmentFailed(
            "no-path", "no candidate path: " + "; ".join(c.reason for c, _ in results), ("goal",)
        )
    best, chosen = min(feasible, key=lambda cp: (cp[0].expected, cp[0].path_length))
    candidates = tuple(c.model_copy(update={"chosen": c is best}) for c, _ in results)
    assert chosen is not None
    return chosen._replace(candidates=candidates)
