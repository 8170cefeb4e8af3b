"""Pairs switched off because no configuration reaches them change no collision answer."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.kin.collision import CollisionWorld, ObstacleShape
from paci_cli.kin.pair_pruning import switch_off_unreachable


def _scene(seed: int) -> list[ObstacleShape]:
    """A table, and boxes, capsules and spheres near and far (seeded)."""
    rng = np.random.default_rng(seed)
    shapes = [ObstacleShape("table", "box", (1.2, 1.0, 0.04), (0.3, 0.0, -0.02))]
    for n in range(6):
        centre = tuple(float(v) for v in rng.uniform([-1.6, -1.6, 0.0], [1.6, 1.6, 1.4]))
        kind = ["box", "capsule", "sphere"][n % 3]
        dims = {
            "box": tuple(float(v) for v in rng.uniform(0.02, 0.3, 3)),
            "capsule": (float(rng.uniform(0.02, 0.2)), float(rng.uniform(0.0, 0.5))),
            "sphere": (float(rng.uniform(0.02, 0.3)),),
        }[kind]
        turn = rng.normal(size=4)
        quaternion = tuple(float(v) for v in turn / np.linalg.norm(turn))
        shapes.append(ObstacleShape(f"o{n}", kind, dims, centre, quaternion))
    return shapes


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), margin=st.sampled_from([0.0, 0.01, 0.05]))
def test_pruned_worlds_answer_as_whole_ones(edo, seed, margin):
    obstacles = _scene(seed)
    whole, pruned = (CollisionWorld(edo, obstacles, margin) for _ in range(2))
    off = switch_off_unreachable(pruned)
    rng = np.random.default_rng(seed)
    q = rng.uniform(edo.lower, edo.upper, (400, len(edo.lower)))
    assert [pruned.in_collision(c) for c in q] == [whole.in_collision(c) for c in q]
    # the pairs switched off are never within their margin, wherever the robot goes
    active = pruned.geometry_data.activeCollisionPairs
    off_pairs = [k for k in range(len(whole.geometry.collisionPairs)) if not active[k]]
    assert len(off_pairs) == off
    data = whole.geometry_data
    for config in q[:100]:
        pin.computeDistances(whole.model, whole.data, whole.geometry, data, config)
        assert all(data.distanceResults[k].min_distance > margin for k in off_pairs)


def test_far_obstacles_are_switched_off_and_near_ones_kept(edo):
    far = ObstacleShape("far", "sphere", (0.1,), (3.0, 0.0, 0.5))
    table = ObstacleShape("table", "box", (1.2, 1.0, 0.04), (0.3, 0.0, -0.02))
    world = CollisionWorld(edo, [table, far], 0.01)
    moving = sum(1 for g in edo.geometries if g.joint != 0)
    assert switch_off_unreachable(world) == moving - len(edo.finger_placements(0.0))
    assert all(world.geometry_data.activeCollisionPairs[k] for k in range(len(edo.self_pairs)))
