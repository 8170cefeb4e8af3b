"""The sensing map (docs/sensing.md): tracker joints → paci's capsule parts, per person.

A YAML file read with paci's strict loader and validated like the task file (located errors):
which message type and topic carry the skeletons, how a marker id or a TF frame name names the
person and the joint, the capsules built between joints (``forearm = elbow–wrist``, a radius),
and the transform from the tracker's frame to the robot base.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, ValidationError, field_validator
from pydantic_core import PydanticCustomError

from paci_cli.errors import Diagnostic, UserError
from paci_cli.formats.common import Identifier, PositiveFloat, StrictModel
from paci_cli.formats.geometry import IDENTITY_POSE, Pose

MESSAGE_TYPES = ("marker_array", "pose_array", "tf")
"""The message kinds a map reads (visualization_msgs/MarkerArray, geometry_msgs/PoseArray,
tf2_msgs/TFMessage)."""
ROS_TYPES = {
    "visualization_msgs/MarkerArray": "marker_array",
    "geometry_msgs/PoseArray": "pose_array",
    "tf2_msgs/TFMessage": "tf",
}
"""ROS message type (without ``/msg/``) → message kind."""
MAX_PARTS = 64
"""Most capsule parts a map defines per person."""


class MappingFileError(UserError):
    """A sensing map has problems; ``diagnostics`` lists them."""


class MarkerIds(StrictModel):
    """How a MarkerArray names people and joints: ``id = person × stride + joint``.

    Attributes:
        person_stride: markers of one person share ``id // person_stride`` (Azure Kinect: 100).
    """

    person_stride: int = Field(100, ge=1, le=1_000_000)


class FrameNames(StrictModel):
    """How a TF child frame names people and joints: a regular expression.

    Attributes:
        pattern: with the named groups ``person`` and ``joint`` (``person`` optional).
    """

    pattern: str = Field(r"^(?P<person>[^/]+)/(?P<joint>.+)$", min_length=1, max_length=200)

    @field_validator("pattern")
    @classmethod
    def _compiles(cls, pattern: str) -> str:
        import re

        try:
            compiled = re.compile(pattern)
        except re.error as exc:
            raise PydanticCustomError(
                "value", "not a regular expression: {why}", {"why": str(exc)}
            ) from None
        if "joint" not in compiled.groupindex:
            raise PydanticCustomError("value", "the pattern needs a (?P<joint>...) group")
        return pattern


class PartSpec(StrictModel):
    """One capsule: from joint ``from`` to joint ``to`` (a sphere at ``from`` without ``to``).

    Attributes:
        name: paci's part name (``forearm``); the trace calls it ``PERSON/name``.
        start: the joint at one end (``from`` in the file).
        end: the joint at the other end (``to``), or none for a sphere.
        radius: the capsule's radius [m].
    """

    name: Identifier
    start: Identifier = Field(alias="from")
    end: Identifier | None = Field(None, alias="to")
    radius: Annotated[float, Field(gt=0.0, le=2.0, allow_inf_nan=False)]


class SensingMapFile(StrictModel):
    """The sensing map file (``version: 1``)."""

    version: Literal[1]
    message: Literal["marker_array", "pose_array", "tf"] | None = None
    topic: Annotated[str, Field(min_length=1, max_length=256)] | None = None
    transform: Pose = IDENTITY_POSE
    markers: MarkerIds = MarkerIds()
    frames: FrameNames = FrameNames()
    joints: dict[str, Identifier] = Field(default_factory=dict, max_length=1000)
    parts: list[PartSpec] = Field(min_length=1, max_length=MAX_PARTS)
    rate: PositiveFloat | None = None
    noise: Annotated[float, Field(ge=0.0, le=0.5, allow_inf_nan=False)] = 0.0

    @field_validator("joints", mode="before")
    @classmethod
    def _keys_as_text(cls, value: Any) -> Any:
        # marker indices are written as numbers (6: elbow_left); the map keeps them as text
        if isinstance(value, dict):
            out: dict[Any, Any] = {}
            for k, v in value.items():
                out[str(k) if isinstance(k, int) and not isinstance(k, bool) else k] = v
            return out
        return value

    @field_validator("parts")
    @classmethod
    def _unique_parts(cls, parts: list[PartSpec]) -> list[PartSpec]:
        names = [p.name for p in parts]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise PydanticCustomError("value", "parts named twice: {names}", {"names": twice})
        return parts


@dataclass(frozen=True)
class SensingMap:
    """A validated map, ready to turn joint positions into capsules.

    Attributes:
        message: the message kind, or ``None`` (taken from the topic's type).
        topic: the topic to read, or ``None`` (the only topic of a known type).
        rotation: tracker → base rotation (3 × 3).
        translation: tracker → base translation [m].
        person_stride: MarkerArray ids per person.
        pattern: TF frame-name pattern.
        joints: tracker joint key → joint name (an absent key keeps its own name).
        parts: the capsule parts.
        rate: the tracker's nominal rate [Hz], or ``None``.
        noise: bound of the tracker's position error [m] (a live source's sensor noise).
        source: the map's file name.
    """

    message: str | None
    topic: str | None
    rotation: np.ndarray
    translation: np.ndarray
    person_stride: int
    pattern: str
    joints: dict[str, str]
    parts: tuple[PartSpec, ...]
    rate: float | None
    noise: float = 0.0
    source: str = ""

    def joint_name(self, key: str) -> str:
        """Paci's name of the tracker's joint ``key``."""
        return self.joints.get(key, key)

    def to_base(self, points: np.ndarray) -> np.ndarray:
        """Points (n × 3) in the tracker frame → the robot base frame [m]."""
        out: np.ndarray = points @ self.rotation.T + self.translation
        return out


def _rotation(q: tuple[float, float, float, float]) -> np.ndarray:
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def mapping_from_data(data: Any, name: str) -> SensingMap:
    """Validate loaded YAML data (with marks) as a sensing map.

    Raises:
        MappingFileError: every problem, located in the file.
    """
    from paci_cli.formats.diagnose import diagnostics_from_validation

    if not isinstance(data, dict):
        raise MappingFileError(
            name, [Diagnostic(name, 1, 1, "not-a-mapping", "a sensing map is a mapping")]
        )
    try:
        model = SensingMapFile.model_validate(data)
    except ValidationError as exc:
        found = [
            replace(d, message=d.message.replace("task file version", "sensing map version"))
            for d in diagnostics_from_validation(exc, data, name, SensingMapFile)
        ]
        raise MappingFileError(f"{name}: invalid sensing map", found) from None
    return SensingMap(
        message=model.message,
        topic=model.topic,
        rotation=_rotation(model.transform.quaternion()),
        translation=np.array(model.transform.xyz, dtype=float),
        person_stride=model.markers.person_stride,
        pattern=model.frames.pattern,
        joints=dict(model.joints),
        parts=tuple(model.parts),
        rate=model.rate,
        noise=model.noise,
        source=name,
    )


def load_mapping(path: Path, display: str | None = None) -> SensingMap:
    """Read and validate a sensing map file.

    Raises:
        MappingFileError: a missing, malformed or invalid file (every problem, located).
    """
    from paci_cli.formats.yaml_loader import YamlLoadError, load_yaml_file

    name = display if display is not None else str(path)
    try:
        data = load_yaml_file(path, name)
    except YamlLoadError as exc:
        raise MappingFileError(f"{name}: invalid YAML", exc.diagnostics) from None
    return mapping_from_data(data, name)


def mapping_schema() -> dict[str, Any]:
    """The JSON Schema of the sensing map file."""
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        **SensingMapFile.model_json_schema(by_alias=True),
        "title": "paci sensing map",
        "description": "Tracker joints to paci's body parts (docs/sensing.md).",
    }
