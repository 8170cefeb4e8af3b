"""URDF preprocessing: capsules, mesh paths, and the joints paci can represent faithfully.

Pinocchio 4 ignores ``<capsule>`` (it logs and drops the geometry). paci rewrites every capsule as
a cylinder of the same size before parsing, remembers which collision elements they were, and
swaps in ``coal.Capsule`` after loading.

Collision meshes are found before pinocchio sees the file: ``package://PKG/rest`` is looked up
in each folder of the search path (see :func:`package_search_path`), plain and ``file://``
paths are taken relative to the URDF's folder; every filename is rewritten to the absolute path
found, and a mesh that cannot be found is an error naming the URDF line and every folder tried.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from paci_cli.errors import RobotModelError

PACKAGE_PATH_ENV = "PACI_PACKAGE_PATH"
"""Environment variable: extra folders (``os.pathsep``-separated) that ``package://`` searches."""

SUPPORTED_JOINTS = ("revolute", "prismatic", "fixed")
"""URDF joint types paci represents (continuous joints need limits: write them as revolute)."""


@dataclass(frozen=True, slots=True)
class UrdfJoint:
    """A joint as the URDF declares it.

    Attributes:
        name: joint name; kind: URDF type; parent, child: link names.
        mimic: name of the joint it mimics, or ``None``; multiplier, offset: the mimic law
            ``q = multiplier * q_leader + offset``.
    """

    name: str
    kind: str
    parent: str
    child: str
    mimic: str | None = None
    multiplier: float = 1.0
    offset: float = 0.0


@dataclass(frozen=True, slots=True)
class PreparedUrdf:
    """The URDF text pinocchio parses, and what paci learned while preparing it.

    Attributes:
        xml: rewritten URDF (capsules as cylinders, absolute mesh paths).
        capsules: pinocchio geometry name → (radius [m], cylinder length [m]).
        joints: every joint, in file order.
        meshes: absolute paths of the collision meshes used.
    """

    xml: str
    capsules: dict[str, tuple[float, float]]
    joints: list[UrdfJoint]
    meshes: list[Path]


def package_search_path(package_dirs: Sequence[Path], urdf_path: Path) -> list[Path]:
    """Folders ``package://`` resolves from, in order.

    The description's (task file's) ``package_dirs``, then the folders of
    :data:`PACKAGE_PATH_ENV`, then ``ROS_PACKAGE_PATH``, then the URDF's own folder and each of
    its parents.
    """
    out: list[Path] = list(package_dirs)
    for variable in (PACKAGE_PATH_ENV, "ROS_PACKAGE_PATH"):
        out += [Path(p) for p in os.environ.get(variable, "").split(os.pathsep) if p]
    folder = urdf_path.resolve().parent
    out += [folder, *folder.parents]
    seen: dict[Path, None] = {}
    for p in out:
        seen.setdefault(p, None)
    return list(seen)


def _line_of(text: str, needle: str) -> int:
    index = text.find(needle)
    return text.count("\n", 0, index) + 1 if index >= 0 else 0


def resolve_mesh(filename: str, urdf_path: Path, search: Sequence[Path]) -> Path | None:
    """The file a URDF mesh ``filename`` names, or ``None`` when it is nowhere to be found."""
    if filename.startswith("package://"):
        rest = filename[len("package://") :]
        package, _, inner = rest.partition("/")
        for folder in search:
            if (folder / package / inner).is_file():
                return (folder / package / inner).resolve()
            if folder.name == package and (folder / inner).is_file():
                return (folder / inner).resolve()
        return None
    path = Path(filename[len("file://") :] if filename.startswith("file://") else filename)
    if not path.is_absolute():
        path = urdf_path.parent / path
    return path.resolve() if path.is_file() else None


def _joints(root: ET.Element, source: str) -> list[UrdfJoint]:
    joints: list[UrdfJoint] = []
    for joint in root.iter("joint"):
        parent, child = joint.find("parent"), joint.find("child")
        if parent is None or child is None:
            continue  # e.g. <joint> inside <transmission>
        name, kind = joint.get("name", ""), joint.get("type", "")
        if kind not in SUPPORTED_JOINTS:
            hint = (
                " (give it <limit lower=... upper=...> and type revolute)"
                if kind == "continuous"
                else ""
            )
            raise RobotModelError(
                f"{source}: joint {name!r} is {kind!r}; paci represents "
                f"{', '.join(SUPPORTED_JOINTS)} joints only{hint}"
            )
        mimic = joint.find("mimic")
        try:
            multiplier = float(mimic.get("multiplier", "1")) if mimic is not None else 1.0
            offset = float(mimic.get("offset", "0")) if mimic is not None else 0.0
        except ValueError:
            raise RobotModelError(f"{source}: joint {name!r} has a malformed <mimic>") from None
        joints.append(
            UrdfJoint(
                name,
                kind,
                parent.get("link", ""),
                child.get("link", ""),
                mimic.get("joint") if mimic is not None else None,
                multiplier,
                offset,
            )
        )
    names = {j.name for j in joints}
    for j in joints:
        if j.mimic is not None and j.mimic not in names:
            raise RobotModelError(f"{source}: joint {j.name!r} mimics unknown joint {j.mimic!r}")
    return joints


def prepare_urdf(urdf_xml: str, urdf_path: Path, package_dirs: Sequence[Path] = ()) -> PreparedUrdf:
    """Rewrite capsules and mesh paths, and list the joints.

    Args:
        urdf_xml: the URDF text.
        urdf_path: where it was read from (mesh paths resolve against its folder).
        package_dirs: folders searched first for ``package://`` meshes.

    Raises:
        RobotModelError: malformed XML, an unsupported joint, a capsule without size, or a
            collision mesh that cannot be found.
    """
    source = str(urdf_path)
    try:
        root = ET.fromstring(urdf_xml)
    except ET.ParseError as exc:
        raise RobotModelError(f"{source}: not a valid URDF (XML error: {exc})") from None
    if root.tag != "robot":
        raise RobotModelError(f"{source}: the root element is <{root.tag}>, expected <robot>")
    joints = _joints(root, source)
    search = package_search_path(package_dirs, urdf_path)
    capsules: dict[str, tuple[float, float]] = {}
    meshes: list[Path] = []
    for link in root.iter("link"):
        name = link.get("name", "")
        for visual in link.findall("visual"):
            link.remove(visual)  # paci draws collision geometry; visual meshes need not exist
        for index, collision in enumerate(link.findall("collision")):
            geometry = collision.find("geometry")
            if geometry is None:
                continue
            mesh = geometry.find("mesh")
            if mesh is not None:
                filename = mesh.get("filename", "")
                found = resolve_mesh(filename, urdf_path, search)
                if found is None:
                    line = _line_of(urdf_xml, filename)
                    where = f"{source}:{line}" if line else source
                    tried = ", ".join(str(p) for p in search)
                    raise RobotModelError(
                        f"{where}: link {name!r}: collision mesh {filename!r} not found "
                        f"(package:// searched robot.package_dirs, ${PACKAGE_PATH_ENV}, "
                        f"$ROS_PACKAGE_PATH and the URDF's folders: {tried})"
                    )
                mesh.set("filename", str(found))
                meshes.append(found)
                continue
            capsule = geometry.find("capsule")
            if capsule is None:
                continue
            try:
                radius = float(capsule.get("radius", "nan"))
                length = float(capsule.get("length", "nan"))
            except ValueError:
                radius = length = float("nan")
            if not (radius > 0 and length >= 0):
                raise RobotModelError(
                    f"{source}: link {name!r} has a <capsule> without a valid radius and length"
                )
            geometry.remove(capsule)
            ET.SubElement(geometry, "cylinder", radius=repr(radius), length=repr(length))
            capsules[f"{name}_{index}"] = (radius, length)
    return PreparedUrdf(ET.tostring(root, encoding="unicode"), capsules, joints, meshes)


def default_planning_joints(joints: Sequence[UrdfJoint], gripper: Sequence[str] = ()) -> list[str]:
    """The joints paci plans with when none are named.

    Every movable joint, in file order, that neither mimics another nor is one of the
    ``gripper`` finger joints.
    """
    return [
        j.name for j in joints if j.kind != "fixed" and j.mimic is None and j.name not in gripper
    ]


def urdf_joints(urdf_path: Path, package_dirs: Sequence[Path] = ()) -> list[UrdfJoint]:
    """Every joint of a URDF file (for ``paci new``: ask joint values by name).

    Raises:
        RobotModelError: the file cannot be read or paci cannot represent it (see
            :func:`prepare_urdf`).
    """
    try:
        text = urdf_path.read_text(encoding="utf-8")
    except OSError as exc:
        raise RobotModelError(f"cannot read URDF {urdf_path}: {exc.strerror}") from None
    return prepare_urdf(text, urdf_path, package_dirs).joints


def srdf_group(srdf_xml: str, group: str, source: str) -> list[str]:
    """Joint names of an SRDF ``<group>`` (nested groups expanded, chains not supported)."""
    try:
        root = ET.fromstring(srdf_xml)
    except ET.ParseError as exc:
        raise RobotModelError(f"{source}: invalid SRDF: {exc}") from None
    groups = {g.get("name", ""): g for g in root.findall("group")}  # definitions, not refs

    def expand(name: str, depth: int = 0) -> list[str]:
        if name not in groups or depth > 8:
            known = ", ".join(sorted(groups)) or "none"
            raise RobotModelError(f"{source}: no SRDF group {name!r} (groups: {known})")
        element = groups[name]
        if element.find("chain") is not None:
            raise RobotModelError(
                f"{source}: group {name!r} is a <chain>; list its joints (or set robot.joints)"
            )
        out = [j.get("name", "") for j in element.findall("joint")]
        for sub in element.findall("group"):
            out += expand(sub.get("name", ""), depth + 1)
        return out

    return expand(group)


def rewrite_capsules(urdf_xml: str, source: str) -> tuple[str, dict[str, tuple[float, float]]]:
    """Replace ``<capsule>`` collision geometry by cylinders (see :func:`prepare_urdf`)."""
    prepared = prepare_urdf(urdf_xml, Path(source))
    return prepared.xml, prepared.capsules
