"""Joint-space path planning: a straight-line check, then an OMPL geometric planner, shortening.

OMPL (ompl 2.x, nanobind) is imported here only. Every OMPL object lives inside
:func:`plan_joint_path` and the path is copied to numpy before it returns, so nothing OMPL
outlives the call (no "nanobind: leaked" reports at exit).
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from paci_cli.kin.collision import CollisionWorld
from paci_cli.kin.robot import FloatArray

StateCheck = Callable[[FloatArray], bool]
"""True when a configuration is free (not in collision)."""


DEFAULT_BUDGET = 20_000
"""Validity checks an offline planner may spend on one motion (``planning_budget``)."""

DEFAULT_GUARD = 60.0
"""Wall-clock guard of one planner call [s]: reaching it is an error, never a result."""


@dataclass(frozen=True, slots=True)
class PlannerOptions:
    """Tunables of :func:`plan_joint_path`.

    The planner stops on work, not on the clock: after ``budget`` validity checks (or as soon
    as a non-optimising planner has a path), so that a seed gives the same path on any machine
    and under any load. ``guard`` only ends a runaway call with :class:`PlannerGuardExceeded`.

    Attributes:
        planner: name of an ``ompl.geometric`` planner.
        budget: validity checks the planner may spend [-] (optimising planners spend it all).
        guard: wall-clock guard [s]; reaching it raises, it never changes a result silently.
        resolution: joint-space step of collision checks along a motion [rad].
        planner_range: longest tree edge for planners that take one [rad].
        seed: OMPL random seed (> 0); the same seed gives the same path.
        densify_step: largest joint step of the returned path [rad].
        shortcut_tries: random shortcuts tried between points along the path (after the
            vertex string pulling); 0 keeps the string-pulled path.
    """

    planner: str = "RRTConnect"
    budget: int = DEFAULT_BUDGET
    guard: float = DEFAULT_GUARD
    resolution: float = 0.02
    planner_range: float = 0.5
    seed: int = 1
    densify_step: float = 0.05
    shortcut_tries: int = 100

    def __post_init__(self) -> None:
        if self.budget < 1:
            raise ValueError("the planning budget must be at least one validity check")
        if self.guard <= 0 or self.resolution <= 0 or self.densify_step <= 0:
            raise ValueError("guard, resolution and densify_step must be > 0")
        if self.seed <= 0:
            raise ValueError("OMPL seeds must be > 0")


class PathResult(NamedTuple):
    """A collision-free joint path and how it was found.

    Attributes:
        path: waypoints, shape (n, dof) [rad], densified to ``densify_step``.
        straight_line: True when the direct motion was free (no planner ran).
        planner: the planner used, or ``None``.
        validity_checks: configurations checked in this call.
        planning_s: time in the planner [s]; shortening_s: time shortening [s].
        length: joint-space length of the path [rad]; straight_length: of the direct motion.
    """

    path: FloatArray
    straight_line: bool
    planner: str | None
    validity_checks: int
    planning_s: float
    shortening_s: float
    length: float
    straight_length: float


class NoPathFound(Exception):
    """The planner found no path within its budget of validity checks."""

    def __init__(self, planner: str, budget: int, validity_checks: int) -> None:
        super().__init__(
            f"{planner} found no collision-free path within its budget of {budget} "
            f"validity checks ({validity_checks} configurations checked in all)"
        )
        self.planner = planner
        self.budget = budget
        self.validity_checks = validity_checks


class PlannerGuardExceeded(Exception):
    """The wall-clock guard ended a planner call before its work budget was spent."""

    def __init__(self, planner: str, guard: float, validity_checks: int, budget: int) -> None:
        super().__init__(
            f"{planner} was stopped by its {guard:g} s guard after {validity_checks} of its "
            f"{budget} validity checks: the result would depend on this machine's speed"
        )
        self.planner = planner
        self.guard = guard
        self.validity_checks = validity_checks


class Clear:
    """A validity check that is "not in collision": free where ``collides`` says no.

    The planner's loops call ``collides`` themselves (one Python call less per check).
    """

    __slots__ = ("collides",)

    def __init__(self, collides: StateCheck) -> None:
        self.collides = collides

    def __call__(self, q: FloatArray) -> bool:
        """True when ``q`` [rad] is free."""
        return not self.collides(q)


class _Counter:
    def __init__(self, free: StateCheck) -> None:
        self.free = free
        self.collides = free.collides if isinstance(free, Clear) else None
        self.calls = 0

    def __call__(self, q: FloatArray) -> bool:
        self.calls += 1
        return self.free(q)

    def all_free(self, points: FloatArray) -> bool:
        """Each point in order up to the first blocked one, counted (one call per point)."""
        n = 0
        collides = self.collides
        if collides is not None:
            for q in points:
                n += 1
                if collides(q):
                    self.calls += n
                    return False
            self.calls += n
            return True
        free = self.free
        for q in points:
            n += 1
            if not free(q):
                self.calls += n
                return False
        self.calls += n
        return True


def path_length(path: FloatArray) -> float:
    """Joint-space length of a polyline [rad]."""
    return float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1))) if len(path) > 1 else 0.0


@functools.lru_cache(maxsize=1024)
def _fractions(steps: int) -> FloatArray:
    """``(np.arange(1, steps + 1) / steps)[:, None]``, read-only, kept per step count."""
    fractions = (np.arange(1, steps + 1) / steps)[:, None]
    fractions.flags.writeable = False
    return fractions


def motion_free(check: StateCheck, a: FloatArray, b: FloatArray, resolution: float) -> bool:
    """True when every configuration on the segment a→b, ``resolution`` apart, is free.

    Point k of n is ``a + (b - a) * (k / n)``, computed for the whole segment at once and
    checked in order from ``a``'s end, up to the first blocked one.
    """
    delta = b - a
    largest = max(map(abs, delta.tolist()))  # = float(np.max(np.abs(delta))), fewer steps
    steps = max(1, math.ceil(largest / resolution))
    points = delta * _fractions(steps)
    points += a  # = a + delta * fractions (addition commutes, bit for bit)
    if isinstance(check, _Counter):
        return check.all_free(points)
    return all(map(check, points))  # lazily, in order: stops at the first blocked point


def densify(path: FloatArray, step: float) -> FloatArray:
    """Insert points so that no joint moves more than ``step`` [rad] between neighbours.

    Point k of n on the edge a→b is ``a + (b - a) * (k / n)``, computed for all edges at once.
    """
    path = np.asarray(path, dtype=float)
    if len(path) < 2:
        return path[:1].copy()
    delta = path[1:] - path[:-1]
    counts = np.maximum(np.ceil(np.abs(delta).max(axis=1) / step), 1.0).astype(np.int64)
    total = int(counts.sum())
    ends = np.cumsum(counts)
    k = np.arange(1, total + 1) - np.repeat(ends - counts, counts)  # 1..n along each edge
    fractions = k / np.repeat(counts, counts)
    out = np.empty((total + 1, path.shape[1]))
    out[0] = path[0]
    out[1:] = (
        np.repeat(path[:-1], counts, axis=0)
        + np.repeat(delta, counts, axis=0) * (fractions[:, None])
    )
    return out


def shortcut(path: FloatArray, check: StateCheck, resolution: float) -> FloatArray:
    """Greedy string pulling: from each kept vertex, jump to the farthest one in free sight."""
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
    """Shorten by joining random pairs of points along the (densified) path when in free sight.

    Unlike string pulling over the planner's vertices, this also cuts corners between points
    inside edges. Deterministic for a seed. Ends with a final string pulling.
    """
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


PLANNING_MARGIN = 0.01
"""Clearance [m] planned motions keep from obstacles: collision checks are discrete (every
0.02 rad), and between two checks a link may move several millimetres."""

ENDPOINT_RELIEF = 0.15
"""Joint-space radius [rad] around a start or goal that is itself closer than the margin to an
obstacle, inside which only true contact counts (so a grasp pose near the table is usable)."""


def padded_check(
    world: CollisionWorld,
    start: FloatArray,
    goal: FloatArray,
    padded: CollisionWorld | None = None,
) -> StateCheck:
    """Validity with :data:`PLANNING_MARGIN` clearance, relieved near tight endpoints.

    ``padded`` is ``world`` with that margin when the caller keeps one (the online planner
    does, moving the human in place); by default it is built here. The endpoint test runs
    only after a padded check failed, and only when an endpoint is tight.
    """
    if padded is None:
        padded = world.with_margin(PLANNING_MARGIN)
    tight = [p for p in (start, goal) if padded.in_collision(p)]
    padded_collides = padded.in_collision
    if not tight:
        return Clear(padded_collides)

    points = [(p, p.tolist()) for p in tight]
    exact_collides = world.in_collision

    def free(q: FloatArray) -> bool:
        if not padded_collides(q):
            return True
        values = q.tolist()
        for p, p_values in points:
            if within_relief(q, p, math.dist(values, p_values)):
                return not exact_collides(q)
        return False

    return free


_RELIEF_LOW = ENDPOINT_RELIEF * (1.0 - 1e-12)
_RELIEF_HIGH = ENDPOINT_RELIEF * (1.0 + 1e-12)


def within_relief(q: FloatArray, p: FloatArray, estimate: float) -> bool:
    """True when ``q`` is closer than :data:`ENDPOINT_RELIEF` to ``p`` [rad], as numpy says.

    The answer is numpy's ``sqrt(d.dot(d)) < ENDPOINT_RELIEF`` (``np.linalg.norm``'s
    arithmetic) for ``d = q - p``. ``estimate`` is the same distance computed otherwise
    (``math.dist``, five times cheaper); both are within a few units of the last place of the
    true norm of the same ``d``, so an estimate farther than 1e-12 (relative) from the radius
    decides alike, and only the rest is computed numpy's way.
    """
    if estimate < _RELIEF_LOW:
        return True
    if estimate > _RELIEF_HIGH:
        return False
    d = q - p
    return math.sqrt(float(d.dot(d))) < ENDPOINT_RELIEF


def _ompl_plan(
    check: _Counter,
    start: FloatArray,
    goal: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
    options: PlannerOptions,
) -> FloatArray | None:
    import ompl.base as ob
    import ompl.geometric as og
    import ompl.util as ou

    dof = len(start)
    ou.setLogLevel(ou.LOG_NONE)  # reseeding after the first plan logs a spurious error
    ou.RNG.setSeed(options.seed)
    ou.setLogLevel(ou.LOG_WARN)
    space = ob.RealVectorStateSpace(dof)
    bounds = ob.RealVectorBounds(dof)
    for i in range(dof):
        bounds.setLow(i, float(lower[i]))
        bounds.setHigh(i, float(upper[i]))
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)
    buffer = np.empty(dof)

    free = check.free
    collides = check.collides
    joints = tuple(range(dof))

    def valid(state: object) -> bool:
        for i in joints:
            buffer[i] = state[i]  # type: ignore[index]
        check.calls += 1
        return free(buffer)

    if collides is not None:
        blocked = collides

        def valid(state: object) -> bool:  # the same, calling the collision test itself
            for i in joints:
                buffer[i] = state[i]  # type: ignore[index]
            check.calls += 1
            return not blocked(buffer)

    setup.setStateValidityChecker(valid)
    info = setup.getSpaceInformation()
    info.setStateValidityCheckingResolution(options.resolution / space.getMaximumExtent())
    planner = getattr(og, options.planner)(info)
    if hasattr(planner, "setRange"):
        planner.setRange(options.planner_range)
    setup.setPlanner(planner)
    a = space.allocState()
    b = space.allocState()
    for i in range(dof):
        a[i] = float(start[i])
        b[i] = float(goal[i])
    setup.setStartAndGoalStates(a, b)
    limit = check.calls + options.budget
    deadline = time.monotonic() + options.guard  # a guard only: reaching it raises below
    guarded = [False]

    def finished() -> bool:
        if check.calls >= limit:
            return True
        if time.monotonic() >= deadline:
            guarded[0] = True
            return True
        return False

    stop = ob.PlannerTerminationCondition(finished)
    setup.solve(stop)
    if guarded[0]:
        del setup, planner, info, space, stop
        raise PlannerGuardExceeded(
            options.planner, options.guard, check.calls - (limit - options.budget), options.budget
        )
    if not setup.haveExactSolutionPath():
        del setup, planner, info, space, stop
        return None
    solution = setup.getSolutionPath()
    out = np.array(
        [[solution.getState(k)[i] for i in range(dof)] for k in range(solution.getStateCount())]
    )
    del solution, setup, planner, info, space, stop
    return out


def plan_joint_path(
    free: StateCheck,
    start: FloatArray,
    goal: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
    options: PlannerOptions | None = None,
) -> PathResult:
    """Find a collision-free joint path from ``start`` to ``goal`` (both must be free).

    The direct motion is tried first; otherwise the chosen OMPL planner runs within its budget
    of validity checks and the path is shortened (string pulling over its vertices, then seeded
    random shortcuts between points along it). The result is densified.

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
