"""The compile keeps one padded world per collision world: it answers as a fresh one would."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.kin.collision import CollisionWorld, ObstacleShape
from paci_cli.kin.planning import PLANNING_MARGIN
from paci_cli.techniques.services import padded_world

TABLE = ObstacleShape("table", "box", (1.2, 1.0, 0.04), (0.3, 0.0, -0.02))
POST = ObstacleShape("post", "cylinder", (0.05, 0.6), (0.35, 0.25, 0.3))


@pytest.fixture(scope="module")
def world(edo):
    return CollisionWorld(edo, [TABLE, POST])


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), width=st.sampled_from([None, 0.0, 0.03, 0.08]))
def test_the_kept_padded_world_answers_as_a_fresh_one(edo, world, seed, width):
    if width is not None:
        world.set_gripper_width(width)
    padded = padded_world(world)
    assert padded is padded_world(world)  # kept, not rebuilt
    assert padded.gripper_width == world.gripper_width
    fresh = world.with_margin(PLANNING_MARGIN)
    rng = np.random.default_rng(seed)
    for q in rng.uniform(edo.lower, edo.upper, (20, edo.nq)):
        assert padded.in_collision(q) == fresh.in_collision(q)


def test_a_world_with_other_obstacles_gets_its_own_padded_world(edo, world):
    other = CollisionWorld(edo, [TABLE])
    assert padded_world(other) is not padded_world(world)
    assert padded_world(other).obstacles == [TABLE]
