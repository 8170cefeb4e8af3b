"""Human sources (docs/sensing.md): what ``--human`` reads, one plugin module per kind.

Built-ins: ``csv`` (paci's trace), ``rosbag`` (ROS 1 / ROS 2 bags through ``rosbags``) and
``rosbridge`` (a live topic, ``rosbridge://HOST:PORT/TOPIC``). Other packages add a kind through
the ``paci.sources`` entry-point group (``name = "package.module:OBJECT"``, an object with
``claims``, ``open``, ``needs_map`` and ``live``, see :class:`~.base.SourceKind`). The first
kind, in registration order, that claims the text opens it; ``csv`` claims last.
"""

from __future__ import annotations

from pathlib import Path

from paci_cli.errors import Diagnostic, UserError
from paci_cli.human.sources.base import OpenedSource, SourceKind
from paci_cli.registry import Registry

ENTRY_POINT_GROUP = "paci.sources"


def _accept(name: str, value: object) -> str | None:
    missing = [a for a in ("claims", "open", "needs_map", "live") if not hasattr(value, a)]
    return f"source {name!r} lacks {', '.join(missing)}" if missing else None


SOURCES: Registry[SourceKind] = Registry("source", ENTRY_POINT_GROUP, _accept)


def _register_builtins() -> None:
    from paci_cli.human.sources import csv, rosbag, rosbridge

    SOURCES.register("rosbag", rosbag.SOURCE, rosbag.RosbagSource.__doc__ or "")
    SOURCES.register("rosbridge", rosbridge.SOURCE, rosbridge.RosbridgeSource.__doc__ or "")
    SOURCES.register("csv", csv.SOURCE, csv.CsvSource.__doc__ or "")


def source_kind(text: str) -> str:
    """The kind that claims ``--human TEXT`` (plugins before the built-in csv)."""
    kinds = SOURCES.kinds()
    ordered = [k for k in kinds if k not in ("rosbag", "rosbridge", "csv")] + [
        "rosbag",
        "rosbridge",
        "csv",
    ]
    for kind in ordered:
        if SOURCES.get(kind).claims(text):
            return kind
    message = f"no human source reads {text!r}"
    raise UserError(message, [Diagnostic("--human", 0, 0, "source", message, _KINDS_HINT)])


_KINDS_HINT = (
    "a CSV trace, a bag (.bag, .db3, .mcap, a ROS 2 bag folder) or rosbridge://HOST:PORT/TOPIC"
)


def open_source(
    text: str, map_path: Path | None = None, stale_after: float | None = None
) -> OpenedSource:
    """Open ``--human TEXT`` with its map (``--map``) when the kind needs one.

    Args:
        text: what the user gave to ``--human``.
        map_path: the sensing map, or ``None``.
        stale_after: ``--stale-after`` [s]: a live source silent this long is a fault.

    Raises:
        UserError: no kind reads the text, a map is missing or bad, the source is bad.
    """
    from paci_cli.human.sources.mapping import load_mapping

    kind = source_kind(text)
    source = SOURCES.get(kind)
    mapping = None
    if source.needs_map:
        if map_path is None:
            message = f"a {kind} source needs --map MAP.yaml (tracker joints to body parts)"
            raise UserError(
                message,
                [Diagnostic("--map", 0, 0, "source", message, "docs/sensing.md shows a map")],
            )
        mapping = load_mapping(map_path, str(map_path))
    elif map_path is not None:
        message = f"--map is for tracker sources; {text} is a paci trace (capsules already)"
        raise UserError(message, [Diagnostic("--map", 0, 0, "source", message)])
    return source.open(text, mapping, stale_after)


_register_builtins()

__all__ = ["ENTRY_POINT_GROUP", "SOURCES", "OpenedSource", "open_source", "source_kind"]
