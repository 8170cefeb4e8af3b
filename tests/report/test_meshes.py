"""The replay's meshes: capsule vertices on the true surface, the robot's at its real radii."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.report import meshes
from paci_cli.report.replay import RobotMesh

point = st.lists(st.floats(-1, 1), min_size=3, max_size=3).map(np.array)


def segment_distance(p, a, b):
    ab = b - a
    length2 = float(np.dot(ab, ab))
    t = 0.0 if length2 < 1e-24 else np.clip(np.dot(p - a, ab) / length2, 0.0, 1.0)
    return np.linalg.norm(p - (a + t * ab))


@given(a=point, b=point, radius=st.floats(0.005, 0.3))
def test_every_capsule_vertex_lies_at_its_radius_from_the_axis(a, b, radius):
    v = meshes.capsule(a, b, radius)
    assert v.shape == (meshes.CAPSULE_VERTICES, 3)
    d = [segment_distance(p, a, b) for p in v]
    assert np.allclose(d, radius, atol=1e-9)


def test_the_capsule_triangles_close_the_surface():
    f = meshes.CAPSULE_FACES
    tris = np.stack([f.i, f.j, f.k], axis=1)
    assert tris.min() == 0 and tris.max() == meshes.CAPSULE_VERTICES - 1
    edges = {}
    for t in tris:
        for x, y in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
            edges[frozenset((x, y))] = edges.get(frozenset((x, y)), 0) + 1
    assert set(edges.values()) == {2}  # closed: every edge shared by exactly two triangles
    assert len(tris) == 2 * meshes.CAPSULE_VERTICES - 4  # Euler: a sphere's triangulation


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_the_robot_mesh_has_each_capsule_at_its_real_radius(edo, seed):
    import pinocchio as pin

    q = np.random.default_rng(seed).uniform(edo.lower, edo.upper)
    mesh = RobotMesh(edo, moving=True)
    vertices = mesh.vertices(q)
    data, gdata = edo.model.createData(), pin.GeometryData(edo.collision_model)
    pin.forwardKinematics(edo.model, data, q)
    pin.updateGeometryPlacements(edo.model, data, edo.collision_model, gdata)
    start = 0
    for index, kind, dims in mesh.shapes:
        count = meshes.CAPSULE_VERTICES if kind == "capsule" else meshes.BOX_VERTICES
        chunk = vertices[start : start + count]
        start += count
        if kind != "capsule":
            continue
        m = gdata.oMg[index]
        axis = m.rotation[:, 2] * dims[1]
        d = [segment_distance(p, m.translation - axis, m.translation + axis) for p in chunk]
        assert np.allclose(d, dims[0], atol=1e-9)
    assert start == len(vertices) and len(mesh.faces.i) > 0
