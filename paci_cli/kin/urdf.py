"""URDF preprocessing: capsule collision geometry that pinocchio's parser would drop.

Pinocchio 4 ignores ``<capsule>`` (it logs and drops the geometry). paci rewrites every capsule as
a cylinder of the same size before parsing, remembers which collision elements they were, and
swaps in ``coal.Capsule`` after loading.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from paci_cli.errors import RobotModelError


def rewrite_capsules(urdf_xml: str, source: str) -> tuple[str, dict[str, tuple[float, float]]]:
    """Replace ``<capsule>`` collision geometry by cylinders.

    Args:
        urdf_xml: the URDF text.
        source: the file name, for errors.

    Returns:
        The rewritten XML and a map from pinocchio geometry name (``<link>_<index>``) to the
        capsule's (radius [m], length of the cylindrical part [m]).

    Raises:
        RobotModelError: the XML is malformed or a capsule lacks its attributes.
    """
    try:
        root = ET.fromstring(urdf_xml)
    except ET.ParseError as exc:
        raise RobotModelError(f"{source}: not a valid URDF (XML error: {exc})") from None
    if root.tag != "robot":
        raise RobotModelError(f"{source}: the root element is <{root.tag}>, expected <robot>")
    capsules: dict[str, tuple[float, float]] = {}
    for link in root.iter("link"):
        name = link.get("name", "")
        for index, collision in enumerate(link.findall("collision")):
            geometry = collision.find("geometry")
            capsule = geometry.find("capsule") if geometry is not None else None
            if geometry is None or capsule is None:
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
    return ET.tostring(root, encoding="unicode"), capsules
