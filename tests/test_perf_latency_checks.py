"""Online planning's collision checks answer as the full pair loop, however they are called.

``CollisionWorld.in_collision`` calls the broad phase through one kept callback per world;
the online planner interleaves checks of its exact and padded worlds and moves the human in
place between attempts. Every answer must stay the full loop's: the plans, runs and sweep rows
rely on the same checks giving the same outcomes.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from paci_cli.kin.collision import CapsuleSet, CollisionWorld, ObstacleShape
from paci_cli.run.replanning import human_worlds
from tests.run.helpers import example_plan


def every_pair(world: CollisionWorld, q: np.ndarray) -> bool:
    """The reference answer: pinocchio's loop over every collision pair."""
    return bool(
        pin.computeCollisions(
            world.model, world.data, world.geometry, world.geometry_data, q, False
        )
    )


def scene() -> tuple[object, list[ObstacleShape]]:
    plan, robot = example_plan()
    static = [
        ObstacleShape(o.name, o.kind, tuple(o.dims), tuple(o.translation), tuple(o.quaternion))
        for o in plan.scene
    ]
    return robot, static


def forearm(y: float, radius: float = 0.05) -> CapsuleSet:
    return CapsuleSet(
        np.array([[0.35, y, 0.05]]), np.array([[0.35, y + 0.3, 0.05]]), np.array([radius])
    )


def test_interleaved_exact_and_padded_checks_answer_as_the_full_loop_across_attempts():
    robot, static = scene()
    rng = np.random.default_rng(11)
    for attempt, y in enumerate((-0.3, -0.1, 0.05)):
        worlds = human_worlds(robot, static, forearm(y), 0.05 * attempt)
        qs = rng.uniform(robot.lower, robot.upper, (80, len(robot.lower)))
        walk = qs[0] + np.cumsum(rng.normal(0.0, 0.04, (80, len(robot.lower))), axis=0)
        walk = np.clip(walk, robot.lower, robot.upper)
        answers = []
        for q in [*qs, *walk]:  # as the planner asks: padded first, exact where relieved
            answers.append((worlds.padded.in_collision(q), worlds.exact.in_collision(q)))
        reference = [
            (every_pair(worlds.padded, q), every_pair(worlds.exact, q)) for q in [*qs, *walk]
        ]
        assert answers == reference
        assert any(a for a, _ in answers) and not all(a for a, _ in answers)


def test_a_human_part_without_volume_falls_back_to_the_full_loop_with_the_same_answers():
    robot, static = scene()
    part = ObstacleShape("human:0", "capsule", (0.1, 0.3), (0.35, -0.1, 0.1))
    world = CollisionWorld(robot, [part, *static])
    rng = np.random.default_rng(5)
    qs = rng.uniform(robot.lower, robot.upper, (60, len(robot.lower)))
    before = [world.in_collision(q) for q in qs]
    assert before == [every_pair(world, q) for q in qs]
    assert any(before)
    world.set_capsule(0, 0.0, 0.0, pin.SE3.Identity())  # the part shrunk to a point
    after = [world.in_collision(q) for q in qs]
    assert after == [every_pair(world, q) for q in qs]
