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
from paci_cli.kin.urdf import rewrite_capsules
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
        xml, capsules = rewrite_capsules(urdf_text, str(urdf_path))
        try:
            self.model = pin.buildModelFromXML(xml)
            self.collision_model = pin.buildGeomFromUrdfString(self.model, xml, pin.COLLISION)
        except (RuntimeError, ValueError) as exc:
            raise RobotModelError(f"pinocchio cannot load {urdf_path}: {exc}") from None
        check_model(self.model, str(urdf_path), description.tool_frame)
        if self.model.nq != self.model.nv or self.model.nq == 0:
            raise RobotModelError(
                f"{urdf_path}: paci supports serial robots with revolute or prismatic joints only"
            )
        for obj in self.collision_model.geometryObjects:
            if obj.name in capsules:
                radius, length = capsules[obj.name]
                obj.geometry = coal.Capsule(radius, length)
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
        self.gripper: GripperDescription | None = description.gripper
        self.geometries = [
            GeometryInfo(o.name, self.model.frames[o.parentFrame].name, o.parentJoint)
            for o in self.collision_model.geometryObjects
        ]
        srdf_text = self._read_srdf()
        self.self_pairs = self._self_collision_pairs(srdf_text)
        digest = hashlib.sha256()
        digest.update(urdf_text.encode())
        digest.update((srdf_text or "").encode())
        digest.update(json.dumps(description.model_dump(exclude={"base_dir"})).encode())
        self.sha256 = digest.hexdigest()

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


_CACHE: dict[tuple[str, str], RobotModel] = {}


def load_robot(description: RobotDescription) -> RobotModel:
    """Load (and cache per process) the robot model of a description."""
    key = (description.model_dump_json(), str(Path(description.base_dir).resolve()))
    if key not in _CACHE:
        _CACHE[key] = RobotModel(description)
    return _CACHE[key]
