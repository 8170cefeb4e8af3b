"""Planning with human occupancy volumes: candidates per threshold, least expected time.

For each threshold (from "ignore the volumes" to "avoid every volume") the segment is planned
with the cells of at least that probability, merged into a few boxes and grown by the reaction
distance, as obstacles; a path planned for fewer obstacles that is clear of these is kept (the
candidates share work and identical ones are reported as such). Each distinct feasible
candidate's execution is predicted by :mod:`paci_cli.techniques.occupancy_prediction` on the
building traces; the least expected time is kept (docs/hov.md states the models).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from paci_cli.human.occupancy import Occupancy, VolumeFileError, load_volumes
from paci_cli.kin.collision import CollisionWorld, ObstacleShape
from paci_cli.kin.pair_pruning import switch_off_unreachable
from paci_cli.kin.robot import FloatArray, RobotModel
from paci_cli.plan.model import CandidateRef, TrajectoryRef
from paci_cli.techniques.contract import PlannedSegment, SegmentFailed, SegmentJob
from paci_cli.techniques.occupancy_prediction import Prediction, Reaction, cell_distances, predict
from paci_cli.techniques.services import finish, free_path, padded_world

CLEARANCE = 0.03
"""Planned candidates keep this much more than t from the cells' boxes [m]: the operator's body
reaches beyond the centres of its cells (about half a cell) and the sensor adds noise."""


def swept_cells(
    robot: RobotModel, q: FloatArray, occupancy: Occupancy, reach: float = 0.0, every: int = 3
) -> np.ndarray:
    """Indices of the cells whose centre lies within ``reach`` [m] of the robot along ``q``.

    With the reaction distance as ``reach``, these are the cells where the operator would
    stop the robot.
    """
    if occupancy.count == 0:
        return np.zeros(0, dtype=int)
    configs = np.asarray(q)[np.unique(np.r_[np.arange(0, len(q), every), len(q) - 1])]
    near = cell_distances(robot, configs, occupancy.centers()).min(axis=0)
    return np.nonzero(near <= reach)[0]


def interference(p: np.ndarray) -> tuple[float, float, float]:
    """(estimate, lower, upper) of the probability of meeting the operator on a path.

    Estimate: 1 - Π(1 - p_v), the cells independent. Lower bound: max p_v (the likeliest cell
    alone). Upper bound: min(1, Σ p_v) (union bound).
    """
    if len(p) == 0:
        return 0.0, 0.0, 0.0
    estimate = float(1.0 - np.prod(1.0 - p))
    return estimate, float(np.max(p)), float(min(1.0, np.sum(p)))


def merged_boxes(occupancy: Occupancy, cells: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """The union of ``cells`` as a few axis-aligned boxes (low, high corners) [m].

    Voxels are merged greedily (runs along x, then rows along y, then slabs along z); other
    cells stay as they are. The union is exact: every merged box is a union of the cells.
    """
    lows, highs = occupancy.lows[cells], occupancy.highs[cells]
    edge = occupancy.voxel
    if edge is None or not len(cells):
        return list(zip(lows, highs, strict=True))
    origin = lows.min(axis=0)
    keys = {tuple(int(v) for v in k) for k in np.rint((lows - origin) / edge)}
    boxes = []
    for start in sorted(keys):
        if start not in keys:
            continue
        i, j, k = start
        i1 = i
        while (i1 + 1, j, k) in keys:
            i1 += 1
        j1 = j
        while all((a, j1 + 1, k) in keys for a in range(i, i1 + 1)):
            j1 += 1
        k1 = k
        while all((a, b, k1 + 1) in keys for a in range(i, i1 + 1) for b in range(j, j1 + 1)):
            k1 += 1
        for a in range(i, i1 + 1):
            for b in range(j, j1 + 1):
                for c in range(k, k1 + 1):
                    keys.discard((a, b, c))
        low = origin + np.array([i, j, k]) * edge
        boxes.append((low, origin + np.array([i1 + 1, j1 + 1, k1 + 1]) * edge))
    return boxes


def _obstacles(occupancy: Occupancy, threshold: float, grow: float) -> list[ObstacleShape]:
    shapes = []
    for n, (lo, hi) in enumerate(merged_boxes(occupancy, occupancy.above(threshold))):
        low, high = lo - grow, hi + grow
        centre = (low + high) / 2.0
        shapes.append(
            ObstacleShape(
                f"hov:{n}",
                "box",
                tuple(float(v) for v in high - low),
                (float(centre[0]), float(centre[1]), float(centre[2])),
            )
        )
    return shapes


def _label(level: float | None) -> str:
    return "ignoring the volumes" if level is None else f"avoiding p >= {level:g}"


def plan_with_volumes(spec: Any, job: SegmentJob) -> PlannedSegment:
    """Plan every candidate, keep the distinct one of least expected execution time."""
    path = job.loaded.base_dir("segments", job.index, "plan", "volumes") / spec.volumes
    try:
        occupancy = load_volumes(path, str(path))
    except VolumeFileError as exc:
        first = exc.diagnostics[0]
        raise SegmentFailed("value", f"occupancy file: {first.message}", ("volumes",)) from None
    levels: list[float | None] = [None, *sorted(spec.thresholds or occupancy.thresholds)[::-1]]
    base_world = job.world
    goal = job.targets[0]
    task = job.loaded.task
    behavior = task.segments[job.index].behavior
    reaction = behavior.distances(task.defaults.distances).reaction
    planned_by_level: list[tuple[float | None, PlannedSegment | None, str, int | None]] = []
    for level in levels:  # fewest obstacles first: a path clear of more is reused
        world = (
            base_world
            if level is None
            else CollisionWorld(
                job.robot,
                [*base_world.obstacles, *_obstacles(occupancy, level, reaction + CLEARANCE)],
            )
        )
        if level is not None and world.in_collision(job.start):
            planned_by_level.append((level, None, "the start lies within t of these volumes", None))
            continue
        if level is not None and world.in_collision(goal):
            planned_by_level.append((level, None, "the goal lies within t of these volumes", None))
            continue
        reuse = next(
            (
                n
                for n, (_, p, _, same) in enumerate(planned_by_level)
                if p is not None and same is None and not _hits(world, p.trajectory.q)
            ),
            None,
        )
        if reuse is not None:
            planned_by_level.append((level, planned_by_level[reuse][1], "", reuse))
            continue
        job.world = world
        try:
            switch_off_unreachable(padded_world(world))  # the planner's many checks
            path = free_path(job, job.start, goal, ("goal",))
            planned = finish(job, path, ("goal",))
        except SegmentFailed as exc:
            planned_by_level.append((level, None, f"no path: {exc.message}", None))
            continue
        finally:
            job.world = base_world
        planned_by_level.append((level, planned, "", None))
    distinct = [p for _, p, _, same in planned_by_level if p is not None and same is None]
    if not distinct:
        raise SegmentFailed(
            "no-path",
            "no candidate path: "
            + "; ".join(f"{_label(lv)}: {why}" for lv, _, why, _ in planned_by_level),
            ("goal",),
        )
    longest = max(p.trajectory.duration for p in distinct)
    stop_time = float(np.max(job.robot.velocity_limits / job.robot.acceleration_limits))
    predictions: dict[int, Prediction] = {}
    for n, (_, option, _, same) in enumerate(planned_by_level):
        if option is None or same is not None:
            continue
        reacting = Reaction(
            reaction,
            behavior.cost_table(),
            1.0 / spec.sensor_rate,
            detour_extra=max(0.0, longest - option.trajectory.duration) + stop_time,
            margin=(occupancy.voxel or 0.0) / 2.0,
        )
        predictions[n] = predict(
            job.robot,
            option.trajectory.q,
            option.trajectory.qd,
            job.retime.step,
            occupancy,
            reacting,
        )
    return _choose(job, occupancy, reaction, planned_by_level, predictions)


def _hits(world: CollisionWorld, q: FloatArray) -> bool:
    """Whether any sample of ``q`` collides (coarse samples first: a hit shows up early)."""
    coarse = np.arange(0, len(q), 8)
    order = np.r_[coarse, np.setdiff1d(np.arange(len(q)), coarse)]
    return any(world.in_collision(q[k]) for k in order)


def _trajectory(planned: PlannedSegment, step: float) -> TrajectoryRef:
    """A candidate's trajectory as plan data (built from our own arrays: no re-validation)."""
    tr = planned.trajectory
    return TrajectoryRef.model_construct(
        step=step,
        t=np.round(tr.t, 9).tolist(),
        q=np.round(tr.q, 9).tolist(),
        qd=np.round(tr.qd, 9).tolist(),
        qdd=np.round(tr.qdd, 9).tolist(),
    )


def _choose(
    job: SegmentJob,
    occupancy: Occupancy,
    reaction: float,
    planned_by_level: list[tuple[float | None, PlannedSegment | None, str, int | None]],
    predictions: dict[int, Prediction],
) -> PlannedSegment:
    """The candidates as plan data; the distinct one of least expected time is chosen."""
    best = min(
        predictions,
        key=lambda n: (
            predictions[n].expected,
            planned_by_level[n][1].stats.path_length,  # type: ignore[union-attr]
        ),
    )
    candidates = []
    for n, (level, planned, why, same) in enumerate(planned_by_level):
        if planned is None:
            candidates.append(CandidateRef(threshold=level, feasible=False, reason=why))
            continue
        source = n if same is None else same
        prediction = predictions[source]
        cells = np.array(prediction.cells, dtype=int)
        _, low, high = interference(occupancy.probability[cells])
        met = prediction.interference
        twin = "" if same is None else f"the same path as {_label(planned_by_level[same][0])}"
        candidates.append(
            CandidateRef(
                threshold=level,
                feasible=True,
                reason=twin,
                distinct=same is None,
                duration=prediction.nominal,
                interference=met,
                pi_lower=round(low, 6),
                pi_upper=round(high, 6),
                delay=round((prediction.stops + prediction.detours) / met, 4) if met else 0.0,
                stops=prediction.stops,
                detours=prediction.detours,
                detour_probability=prediction.detour_probability,
                swept_probability=prediction.swept,
                expected=round(prediction.expected, 4),
                path_length=round(planned.stats.path_length, 4),
                chosen=n == best,
                trajectory=_trajectory(planned, job.retime.step) if same is None else None,
            )
        )
    chosen = planned_by_level[best][1]
    assert chosen is not None
    # listed from "avoid every volume" (the lowest threshold) to "ignore the volumes"
    listed = sorted(candidates, key=lambda c: (c.threshold is None, c.threshold or 0.0))
    return chosen._replace(candidates=tuple(listed))
