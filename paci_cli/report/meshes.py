"""Triangle meshes of the collision shapes the 3D replay draws: capsules, boxes, cylinders.

Every shape of one kind has the same topology (a capsule's vertex count and triangles do not
depend on its size or pose), so a replay stores the triangles once and, per frame, only the
vertices [m].
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from paci_cli.kin.robot import FloatArray

AROUND = 10
"""Vertices around a capsule's axis."""
LATITUDES = 2
"""Rings per hemisphere of a capsule (the equator included), besides the pole."""


class Faces(NamedTuple):
    """Triangles as three index arrays (plotly mesh3d ``i``, ``j``, ``k``)."""

    i: np.ndarray
    j: np.ndarray
    k: np.ndarray

    def shifted(self, offset: int) -> Faces:
        """The same triangles for vertices stored ``offset`` places later."""
        return Faces(self.i + offset, self.j + offset, self.k + offset)


def _ring_faces(rings: int, around: int, first: int) -> list[tuple[int, int, int]]:
    out = []
    for r in range(rings - 1):
        for a in range(around):
            p = first + r * around + a
            q = first + r * around + (a + 1) % around
            out += [(p, q, q + around), (p, q + around, p + around)]
    return out


def _capsule_faces() -> Faces:
    rings = 2 * LATITUDES
    bottom = 1 + rings * AROUND
    tris = [(0, 1 + (a + 1) % AROUND, 1 + a) for a in range(AROUND)]
    tris += _ring_faces(rings, AROUND, 1)
    last = 1 + (rings - 1) * AROUND
    tris += [(bottom, last + a, last + (a + 1) % AROUND) for a in range(AROUND)]
    i, j, k = np.array(tris, dtype=np.int32).T
    return Faces(i, j, k)


CAPSULE_FACES = _capsule_faces()
CAPSULE_VERTICES = 2 + 2 * LATITUDES * AROUND
"""Vertices of every capsule mesh."""


def _axes(direction: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Two unit vectors orthogonal to ``direction`` (a unit vector) and to each other."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(direction[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(direction, helper)
    u /= np.linalg.norm(u)
    return u, np.cross(direction, u)


def capsule(a: FloatArray, b: FloatArray, radius: float) -> FloatArray:
    """Vertices (CAPSULE_VERTICES × 3) [m] of the capsule of segment a–b and ``radius`` [m]."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    axis = b - a
    length = float(np.linalg.norm(axis))
    w = axis / length if length > 1e-12 else np.array([0.0, 0.0, 1.0])
    u, v = _axes(w)
    theta = np.linspace(0.0, 2.0 * np.pi, AROUND, endpoint=False)
    circle = np.outer(np.cos(theta), u) + np.outer(np.sin(theta), v)
    lat = np.linspace(np.pi / 2, 0.0, LATITUDES + 1)[1:]  # from near the pole to the equator
    rings = [b + radius * (np.cos(p) * circle + np.sin(p) * w) for p in lat]
    rings += [a + radius * (np.cos(p) * circle - np.sin(p) * w) for p in lat[::-1]]
    return np.vstack([b + radius * w, *rings, a - radius * w])


def posed_capsule(
    rotation: FloatArray, translation: FloatArray, radius: float, half: float
) -> FloatArray:
    """A capsule along the local z axis (coal's convention), ``half`` the cylinder's length."""
    axis = np.asarray(rotation)[:, 2] * half
    return capsule(translation - axis, translation + axis, radius)


BOX_FACES = Faces(
    np.array([0, 0, 4, 4, 0, 0, 1, 1, 2, 2, 3, 3], dtype=np.int32),
    np.array([1, 2, 5, 6, 1, 5, 2, 6, 3, 7, 0, 4], dtype=np.int32),
    np.array([2, 3, 6, 7, 5, 4, 6, 5, 7, 6, 4, 7], dtype=np.int32),
)
BOX_VERTICES = 8


def box(rotation: FloatArray, translation: FloatArray, half_sides: FloatArray) -> FloatArray:
    """Vertices (8 × 3) [m] of a box of half edge lengths ``half_sides`` [m] at a pose."""
    sx, sy, sz = np.asarray(half_sides, dtype=float)
    local = np.array(
        [
            [-sx, -sy, -sz],
            [sx, -sy, -sz],
            [sx, sy, -sz],
            [-sx, sy, -sz],
            [-sx, -sy, sz],
            [sx, -sy, sz],
            [sx, sy, sz],
            [-sx, sy, sz],
        ]
    )
    return local @ np.asarray(rotation).T + np.asarray(translation)


def merge(parts: list[tuple[FloatArray, Faces]]) -> tuple[FloatArray, Faces]:
    """One mesh of several: vertices stacked, triangles re-indexed."""
    vertices, faces, offset = [], [], 0
    for v, f in parts:
        vertices.append(v)
        faces.append(f.shifted(offset))
        offset += len(v)
    if not vertices:
        return np.zeros((0, 3)), Faces(*(np.zeros(0, dtype=np.int32),) * 3)
    return np.vstack(vertices), Faces(*(np.concatenate(c) for c in zip(*faces, strict=True)))


def quaternion_matrix(q: list[float]) -> FloatArray:
    """Rotation matrix of a unit quaternion (x, y, z, w)."""
    x, y, z, w = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
