"""Online planning around the sensed human: the shared work of replan and reconnect."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from paci_cli.kin.collision import CapsuleSet, CollisionWorld, ObstacleShape, inflated_obstacles
from paci_cli.kin.planning import (
    NoPathFound,
    PlannerOptions,
    densify,
    padded_check,
    plan_joint_path,
)
from paci_cli.kin.retime import RetimeFailed, RetimeOptions, retime_path
from paci_cli.kin.robot import FloatArray, RobotModel
from paci_cli.run.follower import Reference

MIN_INFLATION = 0.005
"""Smallest inflation [m] a replan keeps; closer than this, going around is refused."""


@dataclass(frozen=True, slots=True)
class OnlinePlanning:
    """Tunables of online (re)planning.

    Attributes:
        planner: OMPL planner name.
        time_limit: budget per attempt [s].
        shortcut_tries: random shortcuts after string pulling.
        gridpoints_per_rad: TOPP-RA gridpoints per radian (the result is checked densely and
            slowed down where needed, so fewer gridpoints cost time, never the limits).
    """

    planner: str = "RRTConnect"
    time_limit: float = 0.01
    shortcut_tries: int = 8
    gridpoints_per_rad: float = 50.0


class Detour(NamedTuple):
    """A planned way around.

    Attributes:
        reference: the new trajectory; inflation: the clearance it keeps [m];
        latency: planning and retiming time [s]; validity_checks: configurations checked;
        rejoin_time: when it is back on the original path [s] (inf for a replan).
    """

    reference: Reference
    inflation: float
    latency: float
    validity_checks: int
    rejoin_time: float


class AroundFailed(Exception):
    """No way around was found (the reason is the message)."""


def warm_up() -> None:
    """Import the planning libraries now, so that the first replan's latency is its own."""
    import ompl.geometric  # noqa: F401
    import toppra  # noqa: F401


def effective_inflation(inflation: float, clearance: float) -> float:
    """The inflation a replan from a stop can keep [m].

    The stop may leave the robot closer to the human than R (sensor period, stopping
    distance); the replan then keeps the clearance it has, minus a millimetre, so that the start
    is valid and the new path never gets closer than where the robot already is.
    """
    return min(inflation, clearance - 0.001)


def _world(
    robot: RobotModel,
    static: list[ObstacleShape],
    capsules: CapsuleSet,
    inflation: float,
) -> CollisionWorld:
    return CollisionWorld(robot, [*static, *inflated_obstacles(capsules, inflation)])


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
    began = time.perf_counter()
    if inflation < MIN_INFLATION:
        raise AroundFailed(f"the robot stopped {inflation * 1000:.0f} mm from the human")
    world = _world(robot, static, capsules, inflation)
    if world.in_collision(goal):
        raise AroundFailed("the goal is inside the inflated human")
    planner = PlannerOptions(
        planner=options.planner,
        time_limit=options.time_limit,
        seed=seed,
        shortcut_tries=options.shortcut_tries,
    )
    try:
        result = plan_joint_path(
            padded_check(world, start, goal), start, goal, robot.lower, robot.upper, planner
        )
    except NoPathFound as exc:
        raise AroundFailed(str(exc)) from None
    path = result.path
    if tail is not None and len(tail) > 1:
        path = np.concatenate([path, densify(tail, 0.05)[1:]])
    try:
        sampled = retime_path(
            densify(path, 0.05),
            velocity_limits,
            acceleration_limits,
            RetimeOptions(step=step, gridpoints_per_rad=options.gridpoints_per_rad),
        )
    except RetimeFailed as exc:
        raise AroundFailed(str(exc)) from None
    reference = Reference(sampled.t, sampled.q, sampled.qd, sampled.qdd)
    rejoin = math.inf
    if tail is not None and len(tail) > 1:
        k = int(np.argmin(np.linalg.norm(sampled.q - goal, axis=1)))
        rejoin = float(sampled.t[k])
    return Detour(reference, inflation, time.perf_counter() - began, result.validity_checks, rejoin)


def first_clear_index(
    robot: RobotModel,
    static: list[ObstacleShape],
    capsules: CapsuleSet,
    inflation: float,
    path: FloatArray,
    start_index: int,
    stride: int = 5,
) -> int | None:
    """Index of the first configuration of ``path`` after its blocked part that is clear.

    Scans from ``start_index``: first past the configurations inside the inflated human, then
    to the first one outside it. ``None`` when the path stays blocked to its end.
    """
    world = _world(robot, static, capsules, inflation)
    indices = [*range(start_index, len(path), stride), len(path) - 1]
    blocked = False
    for k in indices:
        inside = world.in_collision(path[k])
        if inside:
            blocked = True
        elif blocked:
            return int(k)
    return None if blocked else start_index
