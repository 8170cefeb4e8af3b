"""The ``rosbag`` source: a recorded ROS 1 ``.bag`` or ROS 2 bag (``.db3``, ``.mcap``).

Read with ``rosbags`` (pure Python, no ROS install). The map names the topic (or the bag has one
topic of a known skeleton type); each message becomes a frame of joints, then capsule rows of a
:class:`~paci_cli.human.trace.HumanTrace` in trace time (0 at the first tracker stamp). A bag is
user input: its size and message count are bounded, and a bad message is an error located at
``file:MESSAGE-INDEX`` (1-based, counting the messages of the topic).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from paci_cli.errors import Diagnostic, UserError
from paci_cli.human.sources.mapping import SensingMap
from paci_cli.human.trace import HumanTrace

MAX_BAG_BYTES = 256 << 20
"""Largest bag paci reads [bytes] (all files of a ROS 2 bag folder together)."""
MAX_MESSAGES = 200_000
"""Most messages paci reads from the skeleton topic."""
SUFFIXES = (".bag", ".db3", ".mcap")
"""File names the rosbag source claims (and ROS 2 bag folders with a metadata.yaml)."""


class BagFileError(UserError):
    """A bag that cannot be read or holds a bad message; ``diagnostics`` locate it."""


@dataclass(frozen=True)
class BagInfo:
    """What was read: topic, type, message count, and frames whose stamp went back."""

    topic: str
    msgtype: str
    messages: int
    reordered: int


def claims(text: str) -> bool:
    """Whether ``--human TEXT`` names a bag (by suffix, or a folder with metadata.yaml)."""
    path = Path(text)
    return path.suffix in SUFFIXES or (path.is_dir() and (path / "metadata.yaml").is_file())


def _fail(name: str, index: int, message: str, hint: str | None = None) -> BagFileError:
    return BagFileError(f"{name}: {message}", [Diagnostic(name, index, 0, "bag", message, hint)])


def _bag_path(path: Path, name: str) -> Path:
    if not path.exists():
        raise BagFileError(
            f"no such bag {name}",
            [Diagnostic(name, 0, 0, "file-not-found", f"no such file or folder: {name}")],
        )
    if (
        path.is_file()
        and path.suffix in (".db3", ".mcap")
        and (path.parent / "metadata.yaml").is_file()
    ):
        path = path.parent  # a ROS 2 bag is its folder
    files = [p for p in path.rglob("*") if p.is_file()] if path.is_dir() else [path]
    size = sum(p.stat().st_size for p in files)
    if size > MAX_BAG_BYTES:
        message = f"the bag has {size} bytes; paci reads at most {MAX_BAG_BYTES}"
        raise BagFileError(message, [Diagnostic(name, 0, 0, "file-too-large", message)])
    return path


def _topic(reader: Any, mapping: SensingMap, name: str) -> Any:
    from paci_cli.human.sources.messages import message_kind

    known = [c for c in reader.connections if message_kind(c.msgtype) is not None]
    if mapping.topic is not None:
        chosen = [c for c in reader.connections if c.topic == mapping.topic]
        if not chosen:
            topics = ", ".join(sorted({c.topic for c in reader.connections})) or "none"
            raise _fail(name, 0, f"no topic {mapping.topic!r} in the bag", f"topics: {topics}")
    else:
        chosen = known
        if len({c.topic for c in chosen}) != 1:
            topics = ", ".join(sorted({c.topic for c in known})) or "none"
            raise _fail(
                name,
                0,
                "the map names no topic and the bag has not exactly one skeleton topic",
                f"set 'topic' in the map; skeleton topics: {topics}",
            )
    kinds = {message_kind(c.msgtype) for c in chosen}
    if None in kinds or len(kinds) != 1:
        raise _fail(
            name,
            0,
            f"topic {chosen[0].topic!r} has type {chosen[0].msgtype}, not a skeleton type",
            "paci reads visualization_msgs/MarkerArray, geometry_msgs/PoseArray and "
            "tf2_msgs/TFMessage",
        )
    kind = kinds.pop()
    if mapping.message is not None and mapping.message != kind:
        raise _fail(
            name,
            0,
            f"the map reads {mapping.message} but {chosen[0].topic!r} carries {chosen[0].msgtype}",
        )
    return chosen


def read_bag(
    path: Path, mapping: SensingMap, display: str | None = None
) -> tuple[HumanTrace, BagInfo]:
    """The trace of a bag's skeleton topic, through the sensing map.

    Raises:
        BagFileError: a missing, too large or unreadable bag; a bad message (located by index).
    """
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    from paci_cli.human.sources.messages import PARSERS, MessageError, message_kind
    from paci_cli.human.sources.people import FrameProblem, PeopleTracker, Row, fallback_stamp
    from paci_cli.human.trace import trace_from_rows

    name = display if display is not None else str(path)
    bag = _bag_path(path, name)
    rows: list[Row] = []
    tracker = PeopleTracker(mapping)
    try:
        reader = AnyReader([bag], default_typestore=get_typestore(Stores.ROS2_HUMBLE))
        reader.open()
    except Exception as exc:  # rosbags raises many kinds on a damaged bag
        raise _fail(name, 0, f"not a readable ROS bag: {exc}") from None
    try:
        connections = _topic(reader, mapping, name)
        total = sum(c.msgcount for c in connections)
        if total > MAX_MESSAGES:
            raise _fail(
                name, 0, f"{total} messages on the topic; paci reads at most {MAX_MESSAGES}"
            )
        kind = message_kind(connections[0].msgtype) or ""
        parse = PARSERS[kind]
        offset: float | None = None
        index = 0
        messages = reader.messages(connections=connections)
        while True:
            index += 1
            try:
                item = next(messages, None)
                if item is None:
                    break
                connection, logtime, raw = item
                message = reader.deserialize(raw, connection.msgtype)
            except Exception as exc:
                raise _fail(name, index, f"message {index} cannot be decoded: {exc}") from None
            if index > MAX_MESSAGES:
                raise _fail(name, index, f"more than {MAX_MESSAGES} messages")
            try:
                frame = parse(message, mapping)
                stamp, offset = fallback_stamp(frame, logtime * 1e-9, offset)
                rows += tracker.update(frame, stamp)
            except (MessageError, FrameProblem) as exc:
                raise _fail(name, index, f"message {index} on {connection.topic}: {exc}") from None
    finally:
        reader.close()
    info = BagInfo(connections[0].topic, connections[0].msgtype, index - 1, tracker.reordered)
    return trace_from_rows(rows, source=name), info


class RosbagSource:
    """ROS 1 .bag and ROS 2 bags (.db3, .mcap) of skeleton messages, read with rosbags."""

    needs_map = True
    live = False

    def claims(self, text: str) -> bool:
        """A ``.bag``/``.db3``/``.mcap`` file or a ROS 2 bag folder."""
        return "://" not in text and claims(text)

    def open(self, text: str, mapping: SensingMap | None, stale_after: float | None) -> Any:
        """Read the bag's skeleton topic into a trace."""
        from paci_cli.human.sources.base import OpenedSource

        if mapping is None:
            raise ValueError("the rosbag source needs a map")
        trace, info = read_bag(Path(text), mapping, text)
        details = {
            "topic": info.topic,
            "type": info.msgtype,
            "messages": info.messages,
            "reordered": info.reordered,
        }
        return OpenedSource("rosbag", text, trace=trace, details=details)


SOURCE = RosbagSource()
