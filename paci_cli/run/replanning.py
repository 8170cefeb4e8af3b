"""Online planning around the sensed human: the shared work of replan and reconnect."""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from paci_cli.kin.collision import CapsuleSet, CollisionWorld, ObstacleShape, inflated_obstacles
from paci_cli.kin.planning import (
    PLANNING_MARGIN,
    NoPathFound,
    PlannerGuardExceeded,
    PlannerOptions,
    densify,
    padded_check,
    plan_joint_path,
)
from paci_cli.kin.retime import RetimeFailed, RetimeOptions, retime_gridpoints, retime_path
from paci_cli.kin.robot import FloatArray, RobotModel
from paci_cli.run.follower import Reference

MIN_INFLATION = 0.005
"""Smallest inflation [m] a replan keeps; closer than this, going around is refused."""


DEFAULT_ONLINE_BUDGET = 2_000
"""Validity checks one online planning attempt may spend (``--planning-budget``)."""


@dataclass(frozen=True, slots=True)
class OnlinePlanning:
    """Tunables of online (re)planning.

    Attributes:
        planner: OMPL planner name.
        budget: validity checks one attempt's planner may spend [-]; the attempt stops on
            this count, never on the clock, so a run is the same on any machine.
        guard: wall-clock guard of one attempt [s]; reaching it ends the run with an error.
        shortcut_tries: random shortcuts after string pulling.
        gridpoints_per_rad: TOPP-RA gridpoints per radian (the result is checked densely and
            slowed down where needed, so fewer gridpoints cost time, never the limits).
        latency: simulated duration of every attempt [s]; ``None``: the robot's
            :class:`~paci_cli.run.latency.LatencyModel` from the work done.
        retry_wait: wait after a first failed attempt [s] (doubling per further failure);
        retry_max_wait: the longest such wait [s]; max_failures: failed attempts after
            which a controller stops trying in this segment.
    """

    planner: str = "RRTConnect"
    budget: int = DEFAULT_ONLINE_BUDGET
    guard: float = 10.0
    shortcut_tries: int = 32
    gridpoints_per_rad: float = 50.0
    latency: float | None = None
    retry_wait: float = 0.5
    retry_max_wait: float = 4.0
    max_failures: int = 8

    def retry_after(self, failures: int) -> float:
        """Wait before the next attempt after ``failures`` consecutive failed ones [s].

        Doubles from ``retry_wait`` up to ``retry_max_wait``; and an unchanged problem is not
        posed again at all (:meth:`paci_cli.run.detours.Problem.change`).
        """
        return float(min(self.retry_max_wait, self.retry_wait * 2.0 ** max(0, failures - 1)))

    def __post_init__(self) -> None:
        if not 0.0 < self.retry_wait <= self.retry_max_wait or self.max_failures < 1:
            raise ValueError("retry waits must be 0 < wait <= max wait; max_failures >= 1")
        if self.budget < 1:
            raise ValueError("the online planning budget must be at least one validity check")
        if self.guard <= 0:
            raise ValueError("the planning guard must be > 0 s")
        if self.latency is not None and not 0.0 <= self.latency < float("inf"):
            raise ValueError("a planning latency must be >= 0 s")


class Work(NamedTuple):
    """What an attempt computed: validity checks and retiming gridpoints [-]."""

    checks: int
    gridpoints: int


class Detour(NamedTuple):
    """A planned way around.

    Attributes:
        reference: the new trajectory; inflation: the clearance it keeps [m];
        work: what computing it took; rejoin_time: when it is back on the original path [s]
        (inf for a replan).
    """

    reference: Reference
    inflation: float
    work: Work
    rejoin_time: float


class AroundFailed(Exception):
    """No way around was found (the reason is the message; ``work`` what the attempt did)."""

    def __init__(self, reason: str, work: Work | None = None) -> None:
        super().__init__(reason)
        self.work = work or Work(0, 0)


class PlanningGuardExceeded(Exception):
    """An online attempt ran into its wall-clock guard: the run cannot go on reproducibly."""


def warm_up() -> None:
    """Import the planning libraries now, so that the first replan's latency is its own."""
    import ompl.geometric  # noqa: F401

    from paci_cli.kin.toppra_import import import_toppra

    import_toppra()


def effective_inflation(inflation: float, clearance: float) -> float:
    """The inflation a replan from a stop can keep [m].

    The stop may leave the robot closer to the human than R (sensor period, stopping
    distance); the replan then keeps the clearance it has, minus a millimetre, so that the start
    is valid and the new path never gets closer than where the robot already is.
    """
    return min(inflation, clearance - 0.001)


class HumanWorlds:
    """The scene with the sensed human's inflated capsules, exact and padded, built once.

    Building a collision world costs about as much as a short attempt's checks, and an attempt
    needed three (the goal and reconnect scans, the planner's padded and exact checks); here
    they are built once per robot, scene and number of human parts, and each attempt moves and
    resizes the human capsules in place — the same shapes, poses and pairs as a fresh world, so
    the same answers.
    """

    def __init__(self, robot: RobotModel, static: list[ObstacleShape], count: int) -> None:
        self.robot = robot
        placeholders = [
            ObstacleShape(f"human:{k}", "capsule", (0.01, 0.0), (0.0, 0.0, 0.0))
            for k in range(count)
        ]
        # the human first: its pairs are tested first, and most blocked configurations of a
        # failing attempt are blocked by the human
        self.exact = CollisionWorld(robot, [*placeholders, *static])
        self.padded = self.exact.with_margin(PLANNING_MARGIN)
        self.first = 0  # the placeholders are the first shapes of both worlds
        self.count = count

    def place(self, capsules: CapsuleSet, inflation: float) -> HumanWorlds:
        """Put the capsules grown by ``inflation`` [m] in both worlds; returns ``self``."""
        for k, shape in enumerate(inflated_obstacles(capsules, inflation)):
            placement = shape.placement()
            radius, length = shape.dims
            for world in (self.exact, self.padded):
                world.set_capsule(self.first + k, radius, length, placement)
        return self


_WORLDS: dict[tuple[int, int, tuple[ObstacleShape, ...], int], HumanWorlds] = {}


def human_worlds(
    robot: RobotModel, static: list[ObstacleShape], capsules: CapsuleSet, inflation: float
) -> HumanWorlds:
    """The worlds of this robot and scene (one set per thread), with these capsules placed."""
    count = len(capsules.radii)
    key = (threading.get_ident(), id(robot), tuple(static), count)
    worlds = _WORLDS.get(key)
    if worlds is None or worlds.robot is not robot:
        if len(_WORLDS) >= 16:
            _WORLDS.clear()
        worlds = _WORLDS[key] = HumanWorlds(robot, static, count)
    return worlds.place(capsules, inflation)


def plan_around(
    robot: RobotModel,
    static: list[ObstacleShape],
    capsules: CapsuleSet,
    inflation: float,
    start: FloatArray,
    goal: FloatArray,
    tail: FloatArray | None,
    velocity_limits: FloatArray,
    acceleration_limits: FloatArray,
    seed: int,
    step: float,
    options: OnlinePlanning | None = None,
) -> Detour:
    """Plan from ``start`` (at rest) to ``goal`` around the capsules grown by ``inflation``.

    Args:
        robot: the robot model.
        static: the scene's obstacles.
        capsules: the sensed human parts.
        inflation: clearance to keep from them [m].
        start: configuration at rest [rad].
        goal: configuration to reach [rad].
        tail: joint path to append after ``goal`` (a reconnect's rest of the original path).
        velocity_limits: [rad/s], scaling applied.
        acceleration_limits: [rad/s^2], scaling applied.
        seed: OMPL seed (> 0).
        step: sample step of the new reference [s].
        options: online planner settings.

    Raises:
        AroundFailed: no collision-free path or no time parameterisation.
    """
    options = options or OnlinePlanning()
    if inflation < MIN_INFLATION:
        raise AroundFailed(f"the robot stopped {inflation * 1000:.0f} mm from the human")
    worlds = human_worlds(robot, static, capsules, inflation)
    world = worlds.exact
    if world.in_collision(goal):
        raise AroundFailed("the goal is inside the inflated human", Work(1, 0))
    planner = PlannerOptions(
        planner=options.planner,
        budget=options.budget,
        guard=options.guard,
        seed=seed,
        shortcut_tries=options.shortcut_tries,
    )
    try:
        result = plan_joint_path(
            padded_check(world, start, goal, worlds.padded),
            start,
            goal,
            robot.lower,
            robot.upper,
            planner,
        )
    except NoPathFound as exc:
        raise AroundFailed(str(exc), Work(exc.validity_checks + 3, 0)) from None
    except PlannerGuardExceeded as exc:
        raise PlanningGuardExceeded(str(exc)) from None
    checks = result.validity_checks + 3  # the goal and the two endpoint margin tests
    path = result.path
    if tail is not None and len(tail) > 1:
        path = np.concatenate([path, densify(tail, 0.05)[1:]])
    retime = RetimeOptions(step=step, gridpoints_per_rad=options.gridpoints_per_rad)
    dense = densify(path, 0.05)
    gridpoints = retime_gridpoints(dense, retime)
    try:
        sampled = retime_path(dense, velocity_limits, acceleration_limits, retime)
    except RetimeFailed as exc:
        raise AroundFailed(str(exc), Work(checks, gridpoints)) from None
    reference = Reference(sampled.t, sampled.q, sampled.qd, sampled.qdd)
    rejoin = math.inf
    if tail is not None and len(tail) > 1:
        k = int(np.argmin(np.linalg.norm(sampled.q - goal, axis=1)))
        rejoin = float(sampled.t[k])
    return Detour(reference, inflation, Work(checks, gridpoints), rejoin)


def first_clear_index(
    robot: RobotModel,
    static: list[ObstacleShape],
    capsules: CapsuleSet,
    inflation: float,
    path: FloatArray,
    start_index: int,
    stride: int = 5,
) -> tuple[int | None, int]:
    """Index of the first configuration of ``path`` after its blocked part that is clear.

    Scans from ``start_index``: first past the configurations inside the inflated human, then
    to the first one outside it. ``None`` when the path stays blocked to its end.

    Returns:
        (the index or ``None``, the configurations checked [-]).
    """
    world = human_worlds(robot, static, capsules, inflation).exact
    indices = [*range(start_index, len(path), stride), len(path) - 1]
    blocked = False
    for n, k in enumerate(indices, start=1):
        inside = world.in_collision(path[k])
        if inside:
            blocked = True
        elif blocked:
            return int(k), n
    return (None if blocked else start_index), len(indices)
