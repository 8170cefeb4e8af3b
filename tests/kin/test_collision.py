from __future__ import annotations

import numpy as np
import pytest

from paci_cli.kin.collision import CapsuleSet, CollisionWorld, DistanceQuery, ObstacleShape

DEG = np.pi / 180
TABLE = ObstacleShape("table", "box", (1.2, 1.0, 0.04), (0.25, 0.0, -0.02))


def test_home_is_free_and_folding_into_the_table_is_not(edo):
    world = CollisionWorld(edo, [TABLE])
    assert not world.in_collision(np.zeros(6))
    folded = np.array([0, 97, 97, 0, 0, 0]) * DEG
    assert world.in_collision(folded)
    assert any(c.second == "table" for c in world.contacts(folded))


def test_self_collision_names_the_links(edo):
    world = CollisionWorld(edo, [])
    q = np.array([0, 99, 99, 0, 100, 0]) * DEG  # gripper folded back onto the base
    contacts = world.contacts(q)
    assert contacts
    links = {name for c in contacts for name in (c.first, c.second)}
    assert links <= {g.link for g in edo.geometries}


def test_adjacent_and_rigid_pairs_are_not_checked(edo):
    parents = list(edo.model.parents)
    for i, j in edo.self_pairs:
        a, b = edo.geometries[i].joint, edo.geometries[j].joint
        assert a != b and parents[a] != b and parents[b] != a


def test_capsules_were_swapped_in(edo):
    import coal

    kinds = {type(o.geometry) for o in edo.collision_model.geometryObjects}
    assert coal.Capsule in kinds
    assert coal.Cylinder not in kinds


def test_distance_to_a_capsule_matches_geometry(edo):
    query = DistanceQuery(edo)
    # at home the arm is a vertical column; the base is fixed (not a moving geometry), so the
    # nearest is link_1 (radius 0.065 m): a capsule of radius 0.05 m on the line x = 0.5 m
    # is 0.5 - 0.05 - 0.065 m away
    capsules = CapsuleSet(
        starts=np.array([[0.5, 0.0, 0.0]]), ends=np.array([[0.5, 0.0, 0.3]]), radii=np.array([0.05])
    )
    assert query.min_distance(np.zeros(6), capsules) == pytest.approx(0.385, abs=1e-6)


def test_distance_is_negative_when_penetrating(edo):
    query = DistanceQuery(edo)
    tcp = edo.tool_pose(np.zeros(6)).translation
    capsules = CapsuleSet(np.array([tcp]), np.array([tcp]), np.array([0.05]))
    assert query.min_distance(np.zeros(6), capsules) < 0
    empty = CapsuleSet(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0))
    assert query.min_distance(np.zeros(6), empty) == float("inf")


@pytest.mark.parametrize("carrying", [False, True])
def test_a_distance_depends_on_the_poses_alone_not_on_earlier_queries(edo, carrying):
    """After a motion, a distance equals a fresh query's at the same joints and capsules.

    The gripper's boxes go through GJK; started from the last query's result (pinocchio's
    default) the sixth digit depended on the motion before, so no distance could be reused.
    """
    for seed in range(100):
        rng = np.random.default_rng(seed)
        q0 = rng.uniform(-1.5, 1.5, 6)
        q1 = q0 + rng.normal(0, 0.2, 6)
        near_tool = edo.tool_pose(q1).translation + rng.uniform(-0.25, 0.25, (4, 3))
        capsules = CapsuleSet(
            near_tool, near_tool + rng.normal(0, 0.1, (4, 3)), rng.uniform(0.02, 0.05, 4)
        )
        moved, fresh = DistanceQuery(edo, 0.026), DistanceQuery(edo, 0.026)
        for query in (moved, fresh):
            query.set_carrying(carrying)
            query.set_capsules(capsules)
        motion = [q0 + s * (q1 - q0) for s in np.linspace(0.0, 1.0, 30)]
        after_motion = [moved.distance(q) for q in motion][-1]
        assert fresh.distance(motion[-1]) == after_motion, seed
