"""Checks of a robot model that pinocchio accepts but paci cannot use safely.

A URDF is read bounded (a path like ``/dev/zero`` or a huge file cannot exhaust memory) and
must be UTF-8. After parsing, no joint's lower limit may exceed its upper one, and the tool
frame must name exactly one frame (a joint named like the tool link would make every pose
target ambiguous).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from paci_cli.errors import RobotModelError
from paci_cli.io import InputError, read_bytes_bounded

MAX_URDF_BYTES = 16 << 20
"""Largest URDF or SRDF paci reads [bytes]."""


def read_robot_file(path: Path, what: str = "URDF") -> str:
    """The text of a URDF/SRDF file, bounded in size and decoded as UTF-8.

    Raises:
        RobotModelError: the file is missing, not a regular file, too large or not UTF-8.
    """
    try:
        raw = read_bytes_bounded(path, MAX_URDF_BYTES)
    except InputError as exc:
        raise RobotModelError(f"cannot read {what} {path}: {exc}") from None
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise RobotModelError(
            f"{what} {path} is not UTF-8 text (line {line}: byte 0x{raw[exc.start]:02x})"
        ) from None


def check_model(model: Any, source: str, tool_frame: str) -> None:
    """Refuse inverted or NaN joint limits and an ambiguous tool frame.

    Args:
        model: the pinocchio model.
        source: the URDF's name, for messages.
        tool_frame: the frame pose targets refer to.

    Raises:
        RobotModelError: with the joint or frame at fault.
    """
    names = list(model.names)[1:]
    lower, upper = list(model.lowerPositionLimit), list(model.upperPositionLimit)
    for k, name in enumerate(names):
        lo, hi = float(lower[k]), float(upper[k])
        if math.isnan(lo) or math.isnan(hi):
            raise RobotModelError(f"{source}: joint {name!r} has a limit that is not a number")
        if lo > hi:
            raise RobotModelError(
                f"{source}: joint {name!r} has lower limit {lo:g} above its upper limit {hi:g}"
            )
    matching = [f for f in model.frames if f.name == tool_frame]
    if len(matching) > 1:
        raise RobotModelError(
            f"{source}: {len(matching)} frames are named {tool_frame!r} (a joint and a link?); "
            "the tool frame must name exactly one"
        )
