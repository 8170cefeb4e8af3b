"""Collision and distance queries of the robot against itself, the static scene and capsules."""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import coal
import numpy as np
import numpy.typing as npt
import pinocchio as pin

from paci_cli.kin.robot import FloatArray, RobotModel

_placements = pin.updateGeometryPlacements
_collisions = pin.computeCollisions
_pair_collides = pin.computeCollision


@dataclass(frozen=True, slots=True)
class ObstacleShape:
    """A static obstacle, independent of the task-file models.

    Attributes:
        name: shown in messages.
        kind: ``box`` (dims = size x, y, z), ``cylinder`` / ``capsule`` (dims = radius, length
            along local z; for a capsule the length of its cylindrical part), ``sphere``
            (dims = radius) [m].
        translation: centre in the robot base frame [m].
        quaternion: orientation (x, y, z, w).
    """

    name: str
    kind: str
    dims: tuple[float, ...]
    translation: tuple[float, float, float]
    quaternion: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)

    def geometry(self) -> coal.CollisionGeometry:
        """The coal geometry of this shape."""
        if self.kind == "box":
            return coal.Box(*self.dims)
        if self.kind == "cylinder":
            return coal.Cylinder(self.dims[0], self.dims[1])
        if self.kind == "capsule":
            return coal.Capsule(self.dims[0], self.dims[1])
        if self.kind == "sphere":
            return coal.Sphere(self.dims[0])
        raise ValueError(f"unknown obstacle kind {self.kind!r}")

    def placement(self) -> pin.SE3:
        """The pose of this shape in the base frame."""
        x, y, z, w = self.quaternion
        rotation = pin.Quaternion(w, x, y, z).normalized().matrix()
        return pin.SE3(rotation, np.array(self.translation, dtype=float))


@dataclass(frozen=True, slots=True)
class Contact:
    """A colliding pair, by the names a user knows: robot links and obstacles."""

    first: str
    second: str

    def __str__(self) -> str:
        return f"{self.first} with {self.second}"


class CollisionWorld:
    """The robot and a static scene, with the pairs worth checking.

    Checked pairs: the robot's self-collision pairs (see RobotModel) and every moving robot
    geometry against every obstacle. Geometry fixed to the base never collides with the scene
    (the robot is mounted on it).
    """

    def __init__(
        self,
        robot: RobotModel,
        obstacles: Sequence[ObstacleShape],
        margin: float = 0.0,
        gripper_width: float | None = None,
    ) -> None:
        """Build the world.

        With ``margin`` [m], robot shapes closer than it to an obstacle count as colliding
        (self-collision stays exact). ``gripper_width`` [m] places the fingers (default: the
        gripper's full opening, as the robot model holds them).
        """
        self.robot = robot
        self.margin = margin
        self.gripper_width: float | None = None
        self.obstacles = list(obstacles)
        self.model = robot.model
        self.data = robot.model.createData()
        self.geometry = pin.GeometryModel()
        # The obstacles come first in the geometry (the broad phase tests the boxes in this
        # order, and a blocked configuration is then found at its first pair); the pairs keep
        # the order robot shape by robot shape, as :meth:`contacts` reports them.
        self.owner: list[str] = []
        for shape in obstacles:
            self.geometry.addGeometryObject(
                pin.GeometryObject(f"obstacle:{shape.name}", 0, shape.placement(), shape.geometry())
            )
            self.owner.append(shape.name)
        self.robot_offset = len(self.owner)
        """Index of the robot's first shape in :attr:`geometry` (its shapes follow in order)."""
        for obj, info in zip(robot.collision_model.geometryObjects, robot.geometries, strict=True):
            self.geometry.addGeometryObject(
                pin.GeometryObject(obj.name, obj.parentJoint, obj.placement, obj.geometry)
            )
            self.owner.append(info.link)
        offset = self.robot_offset
        for i, j in robot.self_pairs:
            self.geometry.addCollisionPair(pin.CollisionPair(offset + i, offset + j))
        for i, info in enumerate(robot.geometries):
            if info.joint == 0:
                continue
            for k in range(offset):
                self.geometry.addCollisionPair(pin.CollisionPair(offset + i, k))
        self.geometry_data = self.geometry.createData()
        if margin > 0:  # obstacles only: the robot's own shapes sit closer than that
            requests = self.geometry_data.collisionRequests
            for k in range(len(robot.self_pairs), len(requests)):
                requests[k].security_margin = margin

        if gripper_width is not None:
            self.set_gripper_width(gripper_width)
        self._broadphase: pin.BroadPhaseManager_NaiveCollisionManager | None = None
        self._witness = [False, -1]  # blocked last time, and by which pair
        self.in_collision: Callable[[FloatArray], bool] = self._every_pair
        """True when configuration ``q`` [rad] collides (stops at the first contact).

        Through the broad phase where that gives the same answers (:meth:`_broad_phase`),
        else :meth:`_every_pair`."""
        self._use_broadphase()

    def _use_broadphase(self) -> None:
        """Check collisions through an AABB pre-test in C++ where that gives the same answers.

        pinocchio's broad phase (:func:`pin.computeCollisions` on a ``BroadPhaseManager``)
        tests only the pairs whose boxes overlap, each box grown by half of its pairs' largest
        ``security_margin + break_distance`` (0.5 mm at least), and runs the very pair test of
        the full loop on them; a skipped pair is therefore farther apart than its margin, where
        that test answers "free" too. The naive manager (every box against every box) is the
        cheapest for a scene of this size. A shape without volume would be left out by the
        manager, so such a world keeps the full loop.
        """
        for obj in self.geometry.geometryObjects:
            obj.geometry.computeLocalAABB()
            if not obj.geometry.aabb_local.volume() > 0.0:
                self._broadphase = None
                self.in_collision = self._every_pair
                return
        self._broadphase = pin.BroadPhaseManager_NaiveCollisionManager(
            self.model, self.geometry, self.geometry_data
        )
        self.in_collision = self._broad_phase()

    def set_capsule(self, index: int, radius: float, length: float, placement: pin.SE3) -> None:
        """Resize and move the capsule obstacle of geometry ``index`` in place [m].

        ``length`` is the cylindrical part's, as in ``coal.Capsule(radius, length)``.
        """
        obj = self.geometry.geometryObjects[index]
        shape = obj.geometry
        shape.radius = radius
        shape.halfLength = length / 2.0  # as coal.Capsule(radius, length) holds it
        shape.computeLocalAABB()  # the broad phase's box of it
        obj.placement = placement
        if not shape.aabb_local.volume() > 0.0:
            self._broadphase = None
            self.in_collision = self._every_pair

    def with_margin(self, margin: float) -> CollisionWorld:
        """The same robot, obstacles and gripper width, with another security margin [m]."""
        return CollisionWorld(self.robot, self.obstacles, margin, self.gripper_width)

    def set_gripper_width(self, width: float) -> None:
        """Move the fingers to opening ``width`` [m] (robots whose URDF models them)."""
        for index, placement in self.robot.finger_placements(width):
            self.geometry.geometryObjects[self.robot_offset + index].placement = placement
        self.gripper_width = width

    def _every_pair(self, q: FloatArray) -> bool:
        """:attr:`in_collision` by pinocchio's loop over every pair (shapes without volume)."""
        return bool(_collisions(self.model, self.data, self.geometry, self.geometry_data, q, True))

    def _broad_phase(self) -> Callable[[FloatArray], bool]:
        """:attr:`in_collision` through the broad phase, as a closure over this world's objects.

        After a blocked configuration, the pair that blocked it is tested first: near it, it
        collides again, and one colliding pair is the answer of the whole test. After a free
        one, the broad phase runs at once (free configurations come in runs too); the pair it
        finds colliding first (the obstacles' boxes come first, the human's first of all) is
        the next one tested first. ``pin.computeCollisions(manager, True)`` is the same pass;
        the overloaded free function costs more to call than the pass itself, so the manager
        is called directly with one callback kept (coal's manager re-initialises it), and the
        closure saves the attribute look-ups of a method: a third fewer instructions per check
        (callgrind, the first 8 000 online checks of the latency benchmark).
        """
        model, data, geometry, geometry_data = (
            self.model,
            self.data,
            self.geometry,
            self.geometry_data,
        )
        manager = self._broadphase
        assert manager is not None
        update, collide = manager.update, manager.collide
        callback = pin.CollisionCallBackDefault(geometry, geometry_data, True)
        witness = self._witness  # [blocked last time, the pair that blocked it]
        placements, pair_collides = _placements, _pair_collides

        def in_collision(q: FloatArray) -> bool:
            placements(model, data, geometry, geometry_data, q)
            if witness[0] and pair_collides(geometry, geometry_data, witness[1]):
                return True
            update(False)
            if not collide(callback):
                witness[0] = False
                return False
            witness[0], witness[1] = True, callback.collisionPairIndex
            return True

        return in_collision

    def switch_off_pair(self, index: int) -> None:
        """Leave collision pair ``index`` out of every later check (it can never collide)."""
        self.geometry_data.deactivateCollisionPair(index)
        if self._witness[1] == index:
            self._witness[:] = [False, -1]

    def contacts(self, q: FloatArray) -> list[Contact]:
        """Every colliding pair at configuration ``q`` [rad], by link and obstacle names."""
        pin.computeCollisions(self.model, self.data, self.geometry, self.geometry_data, q, False)
        found: dict[tuple[str, str], None] = {}
        for k, pair in enumerate(self.geometry.collisionPairs):
            if self.geometry_data.collisionResults[k].isCollision():
                found[(self.owner[pair.first], self.owner[pair.second])] = None
        return [Contact(a, b) for a, b in found]


@dataclass(frozen=True, slots=True)
class CapsuleSet:
    """Capsules given by segment end points and radii (e.g. the human's body parts) [m]."""

    starts: FloatArray
    ends: FloatArray
    radii: FloatArray


_Z = np.array([0.0, 0.0, 1.0])
_EYE = np.eye(3)


def _capsule_placement(start: FloatArray, end: FloatArray) -> tuple[pin.SE3, float]:
    """The pose of a capsule from ``start`` to ``end`` (local z along it) and its length [m]."""
    axis = end - start
    length = math.sqrt(float(axis.dot(axis)))  # np.linalg.norm's own arithmetic, less overhead
    centre = (start + end) / 2.0
    if length < 1e-12:
        return pin.SE3(_EYE, centre), 0.0
    rotation = pin.Quaternion.FromTwoVectors(_Z, axis / length).matrix()
    return pin.SE3(rotation, centre), length


def _placement(capsules: CapsuleSet, k: int) -> tuple[pin.SE3, float, float]:
    """(pose, length [m], radius [m]) of capsule ``k``."""
    return (*_capsule_placement(capsules.starts[k], capsules.ends[k]), float(capsules.radii[k]))


class DistanceQuery:
    """Minimum distance between the robot's moving geometry and a set of capsules.

    The capsules live in a pinocchio GeometryModel beside the robot's shapes, paired only with
    the moving robot shapes; :meth:`set_capsules` moves and resizes them in place (once per
    sensor sample) and :meth:`distance` lets ``pin.computeDistances`` evaluate every pair in
    C++. An optional payload sphere at the tool frame (a carried part) can be switched on.
    """

    def __init__(self, robot: RobotModel, payload_radius: float = 0.0) -> None:
        self.robot = robot
        self.data = robot.model.createData()
        self.moving = [i for i, g in enumerate(robot.geometries) if g.joint != 0]
        self.payload_radius = payload_radius
        self._slots = -1
        self._count = 0
        self._shapes: list[coal.Capsule] = []
        self._payload_pairs: list[int] = []
        self.carrying = False
        self._prepared: tuple[CapsuleSet, list[tuple[pin.SE3, float, float]]] | None = None
        self._last: tuple[Any, bytes, float] | None = None
        """(dtype, bytes of q, distance [m]) of the last query since the capsules or the
        payload last changed: the same joints give the same distance again, exactly."""

    def _allocate(self, count: int) -> None:
        robot = self.robot
        self.geometry = pin.GeometryModel()
        for obj in robot.collision_model.geometryObjects:
            self.geometry.addGeometryObject(
                pin.GeometryObject(obj.name, obj.parentJoint, obj.placement, obj.geometry)
            )
        moving = list(self.moving)
        if self.payload_radius > 0:
            frame = robot.model.frames[robot.tool_frame_id]
            payload = pin.GeometryObject(
                "payload", frame.parentJoint, frame.placement, coal.Sphere(self.payload_radius)
            )
            moving.append(self.geometry.addGeometryObject(payload))
        base = self.geometry.ngeoms
        self._shapes = []
        self._payload_pairs = []
        for k in range(count):
            shape = coal.Capsule(0.01, 0.0)
            self._shapes.append(shape)
            self.geometry.addGeometryObject(
                pin.GeometryObject(f"capsule:{k}", 0, pin.SE3.Identity(), shape)
            )
            for i in moving:
                self.geometry.addCollisionPair(pin.CollisionPair(i, base + k))
                if self.payload_radius > 0 and i == moving[-1]:
                    self._payload_pairs.append(len(self.geometry.collisionPairs) - 1)
        self.geometry_data = self.geometry.createData()
        for request in self.geometry_data.distanceRequests:
            # pinocchio starts GJK from the last query's result; from coal's default guess a
            # distance depends on the poses alone (an EPA depth differed in its last digits)
            request.gjk_initial_guess = coal.GJKInitialGuess.DefaultGuess
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", DeprecationWarning)
                request.enable_cached_gjk_guess = False
        self._base = base
        self._slots = count
        self._last = None
        self.set_carrying(self.carrying)

    def set_carrying(self, carrying: bool) -> None:
        """Include (or not) the payload sphere in the distance."""
        if carrying != self.carrying:
            self._last = None
        self.carrying = carrying
        if self._slots < 0:
            return
        for k in self._payload_pairs:
            if carrying:
                self.geometry_data.activateCollisionPair(k)
            else:
                self.geometry_data.deactivateCollisionPair(k)

    def prepare(self, capsules: CapsuleSet) -> bool:
        """Work out the placement of one more capsule a later :meth:`set_capsules` will place.

        Only the arithmetic moves ahead (the same numbers, one capsule per call, so the work
        spreads over cycles); nothing the distance uses changes. False when all were made.
        """
        prepared = self._prepared
        if prepared is None or prepared[0] is not capsules:
            prepared = self._prepared = (capsules, [])
        done = prepared[1]
        if len(done) < len(capsules.radii):
            done.append(_placement(capsules, len(done)))
            return True
        return False

    def set_capsules(self, capsules: CapsuleSet) -> None:
        """Place the capsules the next :meth:`distance` calls measure against."""
        count = len(capsules.radii)
        self._count = count
        self._last = None
        if count == 0:
            return
        if count != self._slots:
            self._allocate(count)
        prepared = self._prepared
        done = prepared[1] if prepared is not None and prepared[0] is capsules else []
        objects = self.geometry.geometryObjects
        for k in range(count):
            placement, length, radius = done[k] if k < len(done) else _placement(capsules, k)
            shape = self._shapes[k]
            shape.radius = radius
            shape.halfLength = length / 2.0
            objects[self._base + k].placement = placement

    def distance(self, q: FloatArray) -> float:
        """Smallest signed distance [m] to the capsules set last; +inf with none.

        A distance depends on the joints, the capsules and the payload alone (GJK starts from
        coal's default guess), so the same joints (the same bytes) against unchanged capsules
        and payload give the last value again without a query: a robot at rest between two
        sensor samples costs one comparison.
        """
        if self._count == 0:
            return float("inf")
        key = q.tobytes()
        last = self._last
        if last is not None and last[1] == key and last[0] is q.dtype:
            return last[2]
        best = pin.computeDistances(
            self.robot.model, self.data, self.geometry, self.geometry_data, q
        )
        distance = float(self.geometry_data.distanceResults[best].min_distance)
        self._last = (q.dtype, key, distance)
        return distance

    def min_distance(self, q: FloatArray, capsules: CapsuleSet) -> float:
        """Smallest signed distance [m] (negative: penetration); +inf with no capsules."""
        self.set_capsules(capsules)
        return self.distance(q)


def inflated_obstacles(capsules: CapsuleSet, inflation: float) -> list[ObstacleShape]:
    """The capsules grown by ``inflation`` [m], as static obstacles (for replanning)."""
    shapes = []
    for k, (start, end, radius) in enumerate(
        zip(capsules.starts, capsules.ends, capsules.radii, strict=True)
    ):
        placement, length = _capsule_placement(start, end)
        quat = pin.Quaternion(placement.rotation)
        shapes.append(
            ObstacleShape(
                f"human:{k}",
                "capsule",
                (float(radius) + inflation, length),
                (
                    float(placement.translation[0]),
                    float(placement.translation[1]),
                    float(placement.translation[2]),
                ),
                (float(quat.x), float(quat.y), float(quat.z), float(quat.w)),
            )
        )
    return shapes


def _outline_points(geometry: coal.CollisionGeometry, budget: int = 24) -> FloatArray:
    """At most ``budget`` points whose convex hull approximates a shape, in its frame [m]."""
    ring = np.linspace(0.0, 2.0 * np.pi, 8, endpoint=False)
    circle = np.stack([np.cos(ring), np.sin(ring), np.zeros_like(ring)], axis=1)
    if isinstance(geometry, coal.Box):
        hx, hy, hz = (float(v) for v in geometry.halfSide)
        corners = np.array(np.meshgrid([-hx, hx], [-hy, hy], [-hz, hz])).reshape(3, -1).T
        return np.asarray(corners, dtype=float)
    if isinstance(geometry, coal.Sphere):
        r = float(geometry.radius)
        return np.vstack([circle * r, [[0, 0, r], [0, 0, -r]]])
    if isinstance(geometry, coal.Capsule | coal.Cylinder):
        r, h = float(geometry.radius), float(geometry.halfLength)
        rings = [circle * r + [0, 0, h], circle * r - [0, 0, h]]
        poles = [[0, 0, h + r], [0, 0, -h - r]] if isinstance(geometry, coal.Capsule) else []
        return np.vstack([*rings, *([np.array(poles)] if poles else [])])
    if isinstance(geometry, coal.Convex):
        points = np.asarray(geometry.points(), dtype=float)
    elif isinstance(geometry, coal.BVHModelBase):
        points = np.array([geometry.getVertex(k) for k in range(geometry.num_vertices)])
    else:
        return np.zeros((0, 3))
    stride = max(1, len(points) // budget)
    return points[::stride]


def _hull_triangles(points: FloatArray) -> npt.NDArray[np.int64]:
    """Triangles (vertex indices) of the convex hull of ``points``; none when it is flat."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        return np.asarray(ConvexHull(points).simplices, dtype=np.int64)
    except (QhullError, ValueError):
        return np.zeros((0, 3), dtype=np.int64)


def outline_mesh(
    geometry: coal.CollisionGeometry,
) -> tuple[FloatArray, npt.NDArray[np.int64]] | None:
    """A shape as (points [m] in its frame, hull triangles), or ``None`` if it has no volume."""
    points = _outline_points(geometry)
    triangles = _hull_triangles(points)
    return (points, triangles) if len(triangles) else None
