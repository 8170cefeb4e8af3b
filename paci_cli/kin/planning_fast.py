""":func:`kin.planning.plan_joint_path` with its numpy work done a motion or a path at a time.

The same planner, the same checks in the same order with the same answers and the same
counts, the same random numbers and the same path, bit for bit: only the configurations of a
motion check and the points of a densified path are computed in one numpy expression each
instead of one small expression per configuration or per edge (elementwise IEEE arithmetic:
the numbers are those of the one-at-a-time code). The occupancy-volume candidates use it
(:mod:`paci_cli.techniques.occupancy_candidates`); ``tests/test_perf_hov_planning.py`` holds
it equal to :func:`kin.planning.plan_joint_path`.
"""

from __future__ import annotations

import math
import time

import numpy as np

from paci_cli.kin.planning import (
    NoPathFound,
    PathResult,
    PlannerOptions,
    StateCheck,
    _Counter,
    _ompl_plan,
    path_length,
)
from paci_cli.kin.robot import FloatArray


def motion_configs(a: FloatArray, b: FloatArray, resolution: float) -> FloatArray:
    """The configurations :func:`kin.planning.motion_free` checks on a→b, in its order [rad]."""
    steps = max(1, math.ceil(float(np.max(np.abs(b - a))) / resolution))
    fractions = np.arange(1, steps + 1) / steps
    configs: FloatArray = a + (b - a) * fractions[:, None]
    return configs


def motion_free(check: StateCheck, a: FloatArray, b: FloatArray, resolution: float) -> bool:
    """:func:`kin.planning.motion_free`: True when every configuration on a→b is free."""
    return all(map(check, motion_configs(a, b, resolution)))


def densify(path: FloatArray, step: float) -> FloatArray:
    """:func:`kin.planning.densify` (no joint moves more than ``step`` [rad]), all edges at once."""
    path = np.asarray(path, dtype=float)
    if len(path) < 2:
        return path[:1].copy()
    edges = path[1:] - path[:-1]
    counts = np.maximum(1, np.ceil(np.max(np.abs(edges), axis=1) / step)).astype(np.intp)
    total = int(counts.sum())
    offsets = np.repeat(np.cumsum(counts) - counts, counts)
    per_point = np.repeat(counts, counts)
    fractions = (np.arange(total) - offsets + 1) / per_point
    points = (
        np.repeat(path[:-1], counts, axis=0)
        + np.repeat(edges, counts, axis=0) * (fractions[:, None])
    )
    out: FloatArray = np.concatenate([path[:1], points])
    return out


def shortcut(path: FloatArray, check: StateCheck, resolution: float) -> FloatArray:
    """:func:`kin.planning.shortcut`: greedy string pulling over the vertices."""
    if len(path) <= 2:
        return path
    kept = [0]
    i = 0
    while i < len(path) - 1:
        j = len(path) - 1
        while j > i + 1 and not motion_free(check, path[i], path[j], resolution):
            j -= 1
        kept.append(j)
        i = j
    return path[kept]


def random_shortcuts(
    path: FloatArray, check: StateCheck, resolution: float, step: float, tries: int, seed: int
) -> FloatArray:
    """:func:`kin.planning.random_shortcuts`: seeded random shortcuts, then string pulling."""
    rng = np.random.default_rng(seed)
    path = densify(path, step)
    for _ in range(tries):
        if len(path) < 3:
            break
        i, j = sorted(int(k) for k in rng.choice(len(path), 2, replace=False))
        if j - i < 2:
            continue
        if motion_free(check, path[i], path[j], resolution):
            path = densify(np.concatenate([path[: i + 1], path[j:]]), step)
    return shortcut(path, check, resolution)


def plan_joint_path(
    free: StateCheck,
    start: FloatArray,
    goal: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
    options: PlannerOptions | None = None,
) -> PathResult:
    """:func:`kin.planning.plan_joint_path`, the same result (see the module docstring).

    Raises:
        NoPathFound: the planner found nothing within its budget.
        PlannerGuardExceeded: the wall-clock guard stopped the planner first.
    """
    options = options or PlannerOptions()
    check = _Counter(free)
    straight = float(np.linalg.norm(goal - start))
    if motion_free(check, start, goal, options.resolution):
        path = densify(np.array([start, goal]), options.densify_step)
        return PathResult(path, True, None, check.calls, 0.0, 0.0, straight, straight)
    began = time.perf_counter()
    raw = _ompl_plan(check, start, goal, lower, upper, options)
    planning = time.perf_counter() - began
    if raw is None:
        raise NoPathFound(options.planner, options.budget, check.calls)
    raw[0], raw[-1] = start, goal
    began = time.perf_counter()
    short = shortcut(raw, check, options.resolution)
    if options.shortcut_tries > 0:
        short = random_shortcuts(
            short,
            check,
            options.resolution,
            options.densify_step,
            options.shortcut_tries,
            options.seed,
        )
    shortening = time.perf_counter() - began
    path = densify(short, options.densify_step)
    return PathResult(
        path,
        False,
        options.planner,
        check.calls,
        planning,
        shortening,
        path_length(short),
        straight,
    )
