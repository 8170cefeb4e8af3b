"""The online planner's collision worlds, built once and moved in place, answer as fresh ones.

An attempt used to build its worlds (exact and padded) from scratch; now they are kept per
robot and scene and the human capsules are moved and resized in place. What a run relies on
is that every validity answer is the same as a freshly built world's, so that attempts (and
the rows of a sweep) do not change.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.kin.collision import CapsuleSet, CollisionWorld, ObstacleShape, inflated_obstacles
from paci_cli.kin.planning import PLANNING_MARGIN, padded_check
from paci_cli.run.replanning import human_worlds
from tests.run.helpers import example_plan

point = st.tuples(st.floats(0.1, 0.7), st.floats(-0.4, 0.4), st.floats(-0.1, 0.5))


@settings(max_examples=25, deadline=None)
@given(
    parts=st.lists(st.tuples(point, point, st.floats(0.02, 0.2)), min_size=1, max_size=3),
    inflation=st.floats(0.005, 0.3),
    seed=st.integers(0, 10_000),
)
def test_worlds_moved_in_place_answer_as_fresh_ones(parts, inflation, seed):
    plan, robot = example_plan()
    static = [
        ObstacleShape(o.name, o.kind, tuple(o.dims), tuple(o.translation), tuple(o.quaternion))
        for o in plan.scene
    ]
    capsules = CapsuleSet(
        np.array([p[0] for p in parts]),
        np.array([p[1] for p in parts]),
        np.array([p[2] for p in parts]),
    )
    human_worlds(robot, static, capsules, 0.1)  # placed once before, as in a run
    worlds = human_worlds(robot, static, capsules, inflation)
    fresh = CollisionWorld(robot, [*static, *inflated_obstacles(capsules, inflation)])
    fresh_padded = fresh.with_margin(PLANNING_MARGIN)
    rng = np.random.default_rng(seed)
    qs = rng.uniform(robot.lower, robot.upper, (40, len(robot.lower)))
    start, goal = qs[0], qs[1]
    kept = padded_check(worlds.exact, start, goal, worlds.padded)
    built = padded_check(fresh, start, goal)
    for q in qs:
        assert worlds.exact.in_collision(q) == fresh.in_collision(q)
        assert worlds.padded.in_collision(q) == fresh_padded.in_collision(q)
        assert kept(q) == built(q)
        near = start + (q - start) * 0.05  # inside the endpoint relief
        assert kept(near) == built(near)
