"""Write skeleton messages into ROS 1 / ROS 2 bags with ``rosbags`` (examples and tests).

Messages are given as plain dictionaries (the JSON shape rosbridge uses, ROS 2 stamps
``{sec, nanosec}``); every field left out takes its type's default, so a marker needs only its
header, id, action and pose.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Any, Literal

Storage = Literal["ros1", "db3", "mcap"]
"""The bag formats: ROS 1 ``.bag``, ROS 2 sqlite3 (``.db3``) or ``.mcap``."""
BASE_DEFAULTS: dict[str, Any] = {"string": "", "bool": False, "float32": 0.0, "float64": 0.0}


def _typestore(storage: Storage) -> Any:
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS1_NOETIC if storage == "ros1" else Stores.ROS2_HUMBLE)


def build_message(typestore: Any, msgtype: str, data: dict[str, Any]) -> Any:
    """A message object of ``msgtype`` from a dictionary (absent fields: defaults)."""
    import numpy as np
    from rosbags.interfaces import Nodetype

    _, fields = typestore.fielddefs[msgtype]
    values: dict[str, Any] = {}
    for name, (node, desc) in fields:
        given = data.get(name)
        if node == Nodetype.NAME:
            values[name] = build_message(typestore, desc, given or {})
        elif node == Nodetype.BASE:
            base = desc[0]
            default = BASE_DEFAULTS.get(base, 0)
            values[name] = type(default)(given) if given is not None else default
        else:
            (inner, inner_desc), _length = desc
            items = list(given or [])
            if inner == Nodetype.NAME:
                values[name] = [build_message(typestore, inner_desc, item) for item in items]
            else:
                dtype = {"float64": np.float64, "float32": np.float32, "uint8": np.uint8}.get(
                    inner_desc[0], np.float64
                )
                values[name] = np.array(items, dtype=dtype)
    return typestore.types[msgtype](**values)


def write_bag(
    path: Path,
    storage: Storage,
    topic: str,
    msgtype: str,
    messages: Iterable[tuple[int, dict[str, Any]]],
) -> None:
    """Write ``(receive time [ns], message)`` pairs on one topic into a new bag at ``path``.

    ``msgtype`` is the ROS 2 name (``visualization_msgs/msg/MarkerArray``). A ROS 1 bag is one
    file; a ROS 2 bag is a folder (metadata.yaml and the .db3 or .mcap file).
    """
    typestore = _typestore(storage)
    if storage == "ros1":
        from rosbags.rosbag1 import Writer as Writer1

        with Writer1(path) as writer:
            connection = writer.add_connection(topic, msgtype, typestore=typestore)
            for ns, data in messages:
                message = build_message(typestore, msgtype, data)
                writer.write(connection, ns, typestore.serialize_ros1(message, msgtype))
        return
    from rosbags.rosbag2 import StoragePlugin
    from rosbags.rosbag2 import Writer as Writer2

    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    with Writer2(path, version=9, storage_plugin=plugin) as writer2:
        connection2 = writer2.add_connection(topic, msgtype, typestore=typestore)
        for ns, data in messages:
            message = build_message(typestore, msgtype, data)
            writer2.write(connection2, ns, typestore.serialize_cdr(message, msgtype))
