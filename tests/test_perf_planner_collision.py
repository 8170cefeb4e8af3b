"""Cheaper collision checks give the answers of the full pair loop, whatever came before.

``CollisionWorld.in_collision`` tests boxes first (pinocchio's broad phase) and the pair that
collided last before anything else; a planner's every answer — and so every plan, run and
sweep row — relies on these being exactly the answers of testing every pair in turn.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.kin.collision import CapsuleSet, CollisionWorld, ObstacleShape
from paci_cli.kin.planning import PLANNING_MARGIN
from paci_cli.run.replanning import human_worlds
from tests.run.helpers import example_plan

point = st.tuples(st.floats(0.0, 0.8), st.floats(-0.5, 0.5), st.floats(-0.1, 0.7))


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


@settings(max_examples=30, deadline=None)
@given(
    parts=st.lists(st.tuples(point, point, st.floats(0.01, 0.25)), min_size=1, max_size=3),
    inflation=st.floats(0.0, 0.3),
    seed=st.integers(0, 10_000),
)
def test_every_check_answers_as_the_full_pair_loop(parts, inflation, seed):
    robot, static = scene()
    capsules = CapsuleSet(
        np.array([p[0] for p in parts]),
        np.array([p[1] for p in parts]),
        np.array([p[2] for p in parts]),
    )
    worlds = human_worlds(robot, static, capsules, inflation)
    rng = np.random.default_rng(seed)
    # random configurations, and a walk in small steps (the pair that collided last is
    # tried first: consecutive checks near each other exercise it, hits and misses)
    far = rng.uniform(robot.lower, robot.upper, (30, len(robot.lower)))
    walk = far[0] + np.cumsum(rng.normal(0.0, 0.05, (60, len(robot.lower))), axis=0)
    walk = np.clip(walk, robot.lower, robot.upper)
    for world in (worlds.exact, worlds.padded):
        answers = [world.in_collision(q) for q in [*far, *walk]]
        assert answers == [every_pair(world, q) for q in [*far, *walk]]
        # the same configuration, asked again after others, gets the same answer
        assert [world.in_collision(q) for q in reversed(walk)] == answers[::-1][: len(walk)]


def test_the_static_scene_answers_as_the_full_pair_loop_with_and_without_margin(edo):
    table = ObstacleShape("table", "box", (1.2, 1.2, 0.05), (0.3, 0.0, -0.03))
    post = ObstacleShape("post", "cylinder", (0.04, 0.6), (0.35, 0.2, 0.3))
    rng = np.random.default_rng(7)
    qs = rng.uniform(edo.lower, edo.upper, (300, len(edo.lower)))
    for margin in (0.0, PLANNING_MARGIN, 0.05):
        world = CollisionWorld(edo, [table, post], margin)
        answers = [world.in_collision(q) for q in qs]
        assert answers == [every_pair(world, q) for q in qs]
        assert any(answers) and not all(answers)  # both kinds of answer were exercised


def test_contacts_still_name_the_robot_link_first(edo):
    table = ObstacleShape("table", "box", (1.2, 1.2, 0.05), (0.3, 0.0, 0.2))
    world = CollisionWorld(edo, [table])
    found = world.contacts(edo.home)
    assert found, "the raised table cuts through the robot at home"
    assert all(c.second == "table" for c in found if "table" in (c.first, c.second))
    assert world.in_collision(edo.home)


@settings(max_examples=300, deadline=None)
@given(
    q=st.lists(st.floats(-3.0, 3.0), min_size=6, max_size=6),
    direction=st.lists(st.floats(-1.0, 1.0), min_size=6, max_size=6),
    ulps=st.integers(-40, 40),
)
def test_the_endpoint_relief_decides_as_numpy_even_on_its_radius(q, direction, ulps):
    from paci_cli.kin.planning import ENDPOINT_RELIEF, within_relief

    p = np.array(q)
    d = np.array(direction)
    if not np.linalg.norm(d) > 1e-3:
        d = np.ones(6)
    # a point on the radius, moved by a few units of the last place either way
    scale = np.nextafter(ENDPOINT_RELIEF, np.inf if ulps > 0 else -np.inf)
    for _ in range(abs(ulps)):
        scale = np.nextafter(scale, np.inf if ulps > 0 else -np.inf)
    x = p + d / np.linalg.norm(d) * scale
    reference = bool(np.linalg.norm(x - p) < ENDPOINT_RELIEF)
    assert within_relief(x, p, math.dist(x.tolist(), p.tolist())) == reference
    far = p + d * 3.0
    assert within_relief(far, p, math.dist(far.tolist(), p.tolist())) == bool(
        np.linalg.norm(far - p) < ENDPOINT_RELIEF
    )
