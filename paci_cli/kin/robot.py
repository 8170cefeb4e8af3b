"""The robot model: pinocchio kinematics plus coal collision geometry, loaded from a description."""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import coal
import numpy as np
import numpy.typing as npt
import pinocchio as pin

from paci_cli.errors import RobotModelError
from paci_cli.kin.sanity import check_model, read_robot_file
from paci_cli.kin.urdf import PreparedUrdf, default_planning_joints, prepare_urdf, srdf_group
from paci_cli.robots import GripperDescription, RobotDescription

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class GeometryInfo:
    """A collision geometry of the robot: its name, the link it belongs to, its parent joint."""

    name: str
    link: str
    joint: int


class RobotModel:
    """A serial robot: FK, limits and collision geometry.

    Attributes:
        name: model name.
        model: the pinocchio model (revolute/prismatic joints only, nq == nv).
        collision_model: the pinocchio GeometryModel with every robot collision shape.
        joint_names: names of the actuated joints, in configuration order.
        lower, upper: position limits [rad].
        velocity_limits: [rad/s]; acceleration_limits: [rad/s^2].
        home: home configuration [rad].
        tool_frame: name of the frame pose targets refer to.
        gripper: the gripper, or ``None``.
        self_pairs: index pairs of collision_model geometries that are checked against each other.
        sha256: hash of the URDF, SRDF and description, recorded in compiled plans.
    """

    def __init__(self, description: RobotDescription) -> None:
        self.description = description
        self.name = description.name
        urdf_path = description.path(description.urdf)
        urdf_text = read_robot_file(urdf_path)
        package_dirs = [description.path(p) for p in description.package_dirs]
        prepared = prepare_urdf(urdf_text, urdf_path, package_dirs)
        try:
            full = pin.buildModelFromXML(prepared.xml)
            full_geometry = pin.buildGeomFromUrdfString(full, prepared.xml, pin.COLLISION)
        except (RuntimeError, ValueError) as exc:
            raise RobotModelError(f"pinocchio cannot load {urdf_path}: {exc}") from None
        check_model(full, str(urdf_path), description.tool_frame)
        if full.nq != full.nv or full.nq == 0:
            raise RobotModelError(
                f"{urdf_path}: paci supports serial robots with revolute or prismatic joints only"
            )
        srdf_text = self._read_srdf()
        self.full_model = full
        self.planning_joints = _planning_group(description, prepared, srdf_text, str(urdf_path))
        self.gripper: GripperDescription | None = description.gripper
        self.driven = _driven_values(description, prepared, self.planning_joints, str(urdf_path))
        reference = pin.neutral(full)
        for name, value in self.driven.items():
            joint = full.joints[full.getJointId(name)]
            reference[joint.idx_q] = value
        locked = [full.getJointId(name) for name in self.driven]
        self._reference = reference
        if locked:
            self.model, self.collision_model = pin.buildReducedModel(
                full, full_geometry, locked, reference
            )
        else:
            self.model, self.collision_model = full, full_geometry
        chain = list(self.model.names)[1:]
        if description.joints is not None and chain != list(description.joints):
            raise RobotModelError(
                f"{urdf_path}: list the planning joints in chain order: {', '.join(chain)}"
            )
        if any(parent != index - 1 for index, parent in enumerate(self.model.parents) if index):
            raise RobotModelError(
                f"{urdf_path}: the planning joints {', '.join(chain)} are not one serial chain "
                "(branches of a tree cannot be planned together)"
            )
        for obj in self.collision_model.geometryObjects:
            if obj.name in prepared.capsules:
                radius, length = prepared.capsules[obj.name]
                obj.geometry = coal.Capsule(radius, length)
            elif description.collision == "convex" and isinstance(obj.geometry, coal.BVHModelBase):
                obj.geometry.buildConvexHull(True, "Qt")
                obj.geometry = obj.geometry.convex
        if not any(o.parentJoint != 0 for o in self.collision_model.geometryObjects):
            raise RobotModelError(
                f"{urdf_path}: no moving link has <collision> geometry, so paci could check no "
                "collision (visual geometry is not used)"
            )
        self.meshes = prepared.meshes
        self._mimics = [j for j in prepared.joints if j.mimic is not None]
        self._fingers = self._finger_geometries(full_geometry)
        self.data = self.model.createData()
        self.nq: int = self.model.nq
        self.joint_names: list[str] = list(self.model.names)[1:]
        self.lower: FloatArray = np.array(self.model.lowerPositionLimit, dtype=float)
        self.upper: FloatArray = np.array(self.model.upperPositionLimit, dtype=float)
        self.velocity_limits = self._vector(
            description.velocity_limits
            if description.velocity_limits is not None
            else list(self.model.velocityLimit),
            "velocity_limits",
        )
        self.acceleration_limits = self._vector(
            description.acceleration_limits, "acceleration_limits"
        )
        if not (np.all(self.velocity_limits > 0) and np.all(self.acceleration_limits > 0)):
            raise RobotModelError(f"{self.name}: velocity and acceleration limits must be > 0")
        self.home = self._vector(
            description.home if description.home is not None else [0.0] * self.nq, "home"
        )
        if not self.model.existFrame(description.tool_frame):
            frames = [f.name for f in self.model.frames]
            raise RobotModelError(
                f"{urdf_path}: no frame named {description.tool_frame!r} (frames: {frames})"
            )
        self.tool_frame = description.tool_frame
        self.tool_frame_id: int = self.model.getFrameId(description.tool_frame)
        self.geometries = [
            GeometryInfo(o.name, self.model.frames[o.parentFrame].name, o.parentJoint)
            for o in self.collision_model.geometryObjects
        ]
        self.self_pairs = self._self_collision_pairs(srdf_text)
        digest = hashlib.sha256()
        digest.update(urdf_text.encode())
        for mesh in prepared.meshes:
            digest.update(mesh.read_bytes())
        digest.update((srdf_text or "").encode())
        digest.update(json.dumps(description.model_dump(exclude={"base_dir"})).encode())
        self.sha256 = digest.hexdigest()

    def gripper_joints(self, width: float) -> dict[str, float]:
        """Every URDF joint value the gripper sets (mimic joints included) at ``width`` [m]."""
        if self.gripper is None:
            return {}
        leaders = {name: self.gripper.joint_value(width) for name in self.gripper.joints}
        out = dict(leaders)
        for joint in self._mimics:
            if joint.mimic in leaders:
                out[joint.name] = joint.multiplier * leaders[joint.mimic] + joint.offset
        return out

    def _finger_geometries(self, full_geometry: Any) -> list[tuple[int, int, int, Any]]:
        """Geometries the gripper moves: (index, full-model joint, planning joint, placement).

        The placement is the shape's in the frame of the gripper joint that carries it.
        """
        full = self.full_model
        moved = set(self.gripper_joints(0.0))
        out = []
        for index, obj in enumerate(full_geometry.geometryObjects):
            joint = obj.parentJoint
            carrier = joint
            while carrier > 0 and full.names[carrier] not in moved:
                carrier = full.parents[carrier]
            if carrier == 0:
                continue
            parent = carrier
            while parent > 0 and full.names[parent] not in self.planning_joints:
                parent = full.parents[parent]
            reduced = self.collision_model.geometryObjects[index]
            if reduced.name != obj.name:  # pragma: no cover - pinocchio keeps the order
                raise RobotModelError(f"{self.name}: geometry order changed while reducing")
            out.append((index, joint, parent, obj.placement.copy()))
        return out

    def finger_placements(self, width: float) -> list[tuple[int, Any]]:
        """Placements of the shapes the gripper moves, with the gripper open ``width`` [m].

        Each is (geometry index, ``pin.SE3`` in its planning joint's frame); empty for a
        gripper without finger joints.
        """
        if not self._fingers:
            return []
        full = self.full_model
        q = self._reference.copy()
        for name, value in self.gripper_joints(width).items():
            q[full.joints[full.getJointId(name)].idx_q] = value
        data = full.createData()
        pin.forwardKinematics(full, data, q)
        return [
            (index, data.oMi[parent].actInv(data.oMi[joint]) * placement)
            for index, joint, parent, placement in self._fingers
        ]

    def _vector(self, values: list[float], what: str) -> FloatArray:
        if len(values) != self.nq:
            raise RobotModelError(
                f"{self.name}: {what} has {len(values)} values, the robot has {self.nq} joints"
            )
        return np.array(values, dtype=float)

    def _read_srdf(self) -> str | None:
        if self.description.srdf is None:
            return None
        path = self.description.path(self.description.srdf)
        return read_robot_file(path, "SRDF")

    def _self_collision_pairs(self, srdf_text: str | None) -> list[tuple[int, int]]:
        """Pairs of robot geometries worth checking.

        Excluded: shapes on the same rigid body, shapes on adjacent bodies (parent and child
        joint), pairs an SRDF disables, and pairs already in contact at the home configuration.
        """
        disabled: set[frozenset[str]] = set()
        if srdf_text is not None:
            import xml.etree.ElementTree as ET

            try:
                root = ET.fromstring(srdf_text)
            except ET.ParseError as exc:
                raise RobotModelError(f"{self.description.srdf}: invalid SRDF: {exc}") from None
            for entry in root.iter("disable_collisions"):
                disabled.add(frozenset((entry.get("link1", ""), entry.get("link2", ""))))
        parents = list(self.model.parents)
        pairs: list[tuple[int, int]] = []
        for i, a in enumerate(self.geometries):
            for j in range(i + 1, len(self.geometries)):
                b = self.geometries[j]
                if a.joint == b.joint or parents[a.joint] == b.joint or parents[b.joint] == a.joint:
                    continue
                if frozenset((a.link, b.link)) in disabled:
                    continue
                pairs.append((i, j))
        touching_at_home = set(self._colliding_pairs(self.home, pairs))
        return [p for p in pairs if p not in touching_at_home]

    def _colliding_pairs(
        self, q: FloatArray, pairs: list[tuple[int, int]]
    ) -> list[tuple[int, int]]:
        data = self.collision_model.createData()
        pin.forwardKinematics(self.model, self.data, q)
        pin.updateGeometryPlacements(self.model, self.data, self.collision_model, data)
        request = coal.CollisionRequest()
        hits = []
        for i, j in pairs:
            result = coal.CollisionResult()
            if coal.collide(
                self.collision_model.geometryObjects[i].geometry,
                data.oMg[i],
                self.collision_model.geometryObjects[j].geometry,
                data.oMg[j],
                request,
                result,
            ):
                hits.append((i, j))
        return hits

    def within_limits(self, q: FloatArray, tol: float = 1e-9) -> bool:
        """True when every joint of ``q`` [rad] is within its position limits."""
        return bool(np.all(q >= self.lower - tol) and np.all(q <= self.upper + tol))

    def tool_pose(self, q: FloatArray) -> Any:
        """Return the tool frame pose (``pin.SE3``) in the base frame for configuration ``q``."""
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.data.oMf[self.tool_frame_id].copy()

    def frame_pose(self, q: FloatArray, frame: str) -> Any:
        """Return the pose (``pin.SE3``) of any named frame for configuration ``q``."""
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.data.oMf[self.model.getFrameId(frame)].copy()


def _planning_group(
    description: RobotDescription, prepared: PreparedUrdf, srdf_text: str | None, source: str
) -> list[str]:
    """The planning joints, in URDF order, checked against the URDF."""
    movable = [j for j in prepared.joints if j.kind != "fixed"]
    by_name = {j.name: j for j in movable}
    gripper = set(description.gripper.joints) if description.gripper is not None else set()
    if description.joints is not None:
        wanted, origin = list(description.joints), "robot.joints"
    elif description.group is not None:
        if srdf_text is None:
            raise RobotModelError(f"{source}: robot group {description.group!r} needs an SRDF")
        wanted = srdf_group(srdf_text, description.group, str(description.srdf))
        origin = f"SRDF group {description.group!r}"
    else:
        wanted = default_planning_joints(prepared.joints, sorted(gripper))
        origin = "the URDF's movable joints"
    for name in wanted:
        if name not in by_name:
            known = ", ".join(by_name) or "none"
            raise RobotModelError(
                f"{source}: {origin} names {name!r}, which is not a movable joint "
                f"(movable joints: {known})"
            )
        joint = by_name[name]
        if joint.mimic is not None:
            raise RobotModelError(
                f"{source}: {origin} includes {name!r}, which mimics {joint.mimic!r}; "
                "plan with the leader only"
            )
        if name in gripper:
            raise RobotModelError(f"{source}: {name!r} is a gripper joint, not a planning joint")
    chosen = set(wanted)
    for joint in movable:
        if joint.mimic in chosen:
            raise RobotModelError(
                f"{source}: joint {joint.name!r} mimics planning joint {joint.mimic!r}; "
                "paci cannot plan coupled joints faithfully"
            )
    if not wanted:
        raise RobotModelError(f"{source}: {origin} has no planning joints")
    return [j.name for j in movable if j.name in chosen]  # URDF order; the model's is checked


def _driven_values(
    description: RobotDescription, prepared: PreparedUrdf, planning: list[str], source: str
) -> dict[str, float]:
    """Every movable joint outside the planning group, with the value it is held at.

    Gripper joints (and the joints that mimic them) sit at the gripper's full opening, the
    widest the fingers get; other joints at ``description.fixed`` (0 when not given), their
    mimics following.
    """
    gripper = description.gripper
    leaders: dict[str, float] = {}
    if gripper is not None:
        names = {j.name for j in prepared.joints if j.kind != "fixed"}
        for name in gripper.joints:
            if name not in names:
                raise RobotModelError(f"{source}: gripper joint {name!r} is not in the URDF")
            leaders[name] = gripper.joint_value(gripper.max_width)
    for name in description.fixed:
        if name in planning:
            raise RobotModelError(f"{source}: {name!r} is both fixed and a planning joint")
    out: dict[str, float] = {}
    for joint in prepared.joints:
        if joint.kind == "fixed" or joint.name in planning:
            continue
        if joint.name in leaders:
            out[joint.name] = leaders[joint.name]
        elif joint.mimic is not None:
            lead = leaders.get(joint.mimic, description.fixed.get(joint.mimic, 0.0))
            out[joint.name] = joint.multiplier * lead + joint.offset
        else:
            out[joint.name] = description.fixed.get(joint.name, 0.0)
    return out


_CACHE: dict[tuple[str, str], RobotModel] = {}


def load_robot(description: RobotDescription) -> RobotModel:
    """Load (and cache per process) the robot model of a description."""
    key = (description.model_dump_json(), str(Path(description.base_dir).resolve()))
    if key not in _CACHE:
        _CACHE[key] = RobotModel(description)
    return _CACHE[key]
