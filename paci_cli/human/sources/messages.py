"""Skeleton messages → joint positions per person (MarkerArray, PoseArray, TFMessage).

One parser serves both the decoded messages of a bag (``rosbags`` objects: attributes) and the
JSON of rosbridge (dictionaries): a field is read by name from either. A message that does not
fit its type raises :class:`MessageError` with what is wrong; the caller locates it (the bag's
message index, or the live topic).
"""

from __future__ import annotations

import math
import re
from typing import Any, NamedTuple

from paci_cli.human.sources.mapping import SensingMap

MAX_ENTRIES = 4096
"""Most markers, poses or transforms one message may hold."""
ADD, DELETE, DELETEALL = 0, 2, 3
"""visualization_msgs/Marker actions (MODIFY is ADD)."""


class MessageError(ValueError):
    """A message that does not fit its type (a missing field, a non-finite number, too big)."""


class Frame(NamedTuple):
    """The joints seen in one message.

    Attributes:
        stamp: the tracker's capture time (header stamp) [s].
        people: person → joint name → position in the tracker frame [m].
        left: people the message takes off the scene (marker DELETE).
        clear: every person left (marker DELETEALL, an empty PoseArray).
        complete: the message lists everyone tracked (MarkerArray, PoseArray), so a person
            missing from it has left; a TFMessage may carry only some frames.
    """

    stamp: float
    people: dict[str, dict[str, tuple[float, float, float]]]
    left: frozenset[str]
    clear: bool
    complete: bool = True


def _get(obj: Any, name: str) -> Any:
    try:
        return obj[name] if isinstance(obj, dict) else getattr(obj, name)
    except (KeyError, AttributeError, TypeError):
        raise MessageError(f"no field '{name}'") from None


def _number(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise MessageError(f"{what} is not a number") from None
    out = float(value)
    if not math.isfinite(out):
        raise MessageError(f"{what} is not finite")
    return out


def stamp_of(header: Any) -> float:
    """A header's stamp [s] (ROS 2 ``sec``/``nanosec`` or ROS 1 ``secs``/``nsecs``)."""
    stamp = _get(header, "stamp")
    if isinstance(stamp, dict) and "secs" in stamp:
        sec, nsec = stamp["secs"], stamp.get("nsecs", 0)
    else:
        sec, nsec = _get(stamp, "sec"), _get(stamp, "nanosec")
    return _number(sec, "stamp.sec") + _number(nsec, "stamp.nanosec") * 1e-9


def _point(obj: Any, what: str) -> tuple[float, float, float]:
    return (
        _number(_get(obj, "x"), f"{what}.x"),
        _number(_get(obj, "y"), f"{what}.y"),
        _number(_get(obj, "z"), f"{what}.z"),
    )


def _entries(msg: Any, name: str) -> list[Any]:
    entries = _get(msg, name)
    if not isinstance(entries, list | tuple):
        raise MessageError(f"'{name}' is not a list")
    if len(entries) > MAX_ENTRIES:
        raise MessageError(f"{len(entries)} {name}: paci reads at most {MAX_ENTRIES} per message")
    return list(entries)


def _int(value: Any, what: str) -> int:
    number = _number(value, what)
    if number != int(number):
        raise MessageError(f"{what} is not an integer")
    return int(number)


def parse_marker_array(msg: Any, mapping: SensingMap) -> Frame:
    """A MarkerArray: one marker per joint, ``id = person × stride + joint``."""
    people: dict[str, dict[str, tuple[float, float, float]]] = {}
    left: set[str] = set()
    clear = False
    stamp = -math.inf
    for i, marker in enumerate(_entries(msg, "markers")):
        action = _int(_get(marker, "action"), f"markers[{i}].action")
        if action == DELETEALL:
            clear = True
            continue
        ident = _int(_get(marker, "id"), f"markers[{i}].id")
        if ident < 0:
            raise MessageError(f"markers[{i}].id {ident} is negative")
        person = f"p{ident // mapping.person_stride}"
        if action == DELETE:
            left.add(person)
            continue
        stamp = max(stamp, stamp_of(_get(marker, "header")))
        position = _point(_get(_get(marker, "pose"), "position"), f"markers[{i}].pose.position")
        joint = mapping.joint_name(str(ident % mapping.person_stride))
        people.setdefault(person, {})[joint] = position
    return Frame(stamp if people else math.nan, people, frozenset(left), clear)


def parse_pose_array(msg: Any, mapping: SensingMap) -> Frame:
    """A PoseArray: one person (``p0``), pose ``i`` is joint ``i``."""
    stamp = stamp_of(_get(msg, "header"))
    joints = {
        mapping.joint_name(str(i)): _point(_get(pose, "position"), f"poses[{i}].position")
        for i, pose in enumerate(_entries(msg, "poses"))
    }
    return Frame(stamp, {"p0": joints} if joints else {}, frozenset(), not joints)


def parse_tf(msg: Any, mapping: SensingMap) -> Frame:
    """A TFMessage: a child frame per joint, named by the map's pattern; others ignored."""
    pattern = re.compile(mapping.pattern)
    people: dict[str, dict[str, tuple[float, float, float]]] = {}
    stamp = -math.inf
    for i, transform in enumerate(_entries(msg, "transforms")):
        child = _get(transform, "child_frame_id")
        match = pattern.match(child) if isinstance(child, str) else None
        if match is None:
            continue
        groups = match.groupdict()
        person = groups.get("person") or "p0"
        joint = mapping.joint_name(groups["joint"])
        stamp = max(stamp, stamp_of(_get(transform, "header")))
        where = _get(_get(transform, "transform"), "translation")
        people.setdefault(person, {})[joint] = _point(where, f"transforms[{i}].translation")
    return Frame(stamp if people else math.nan, people, frozenset(), False, complete=False)


PARSERS = {"marker_array": parse_marker_array, "pose_array": parse_pose_array, "tf": parse_tf}
"""Message kind → parser."""


def message_kind(ros_type: str) -> str | None:
    """The message kind of a ROS type name (``visualization_msgs/msg/MarkerArray``), if read."""
    from paci_cli.human.sources.mapping import ROS_TYPES

    return ROS_TYPES.get(ros_type.replace("/msg/", "/"))
