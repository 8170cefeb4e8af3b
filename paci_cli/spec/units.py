"""Angle-unit mistakes: radians written in a degrees file, or degrees in a radians file.

A task file gives all its angles in one unit (``units: {angles: deg}`` or radians). Two
mistakes pass the schema and show up later, if at all, as "unreachable" or as a wrong pose:

- in a degrees file, a vector that looks like radians: every value within one turn in
  radians (|v| <= 2π) and some non-zero value not a whole number, e.g. ``rpy: [3.14159, 0,
  0]`` or ``joints: [0, 1.2, 0.5, 0, 1.0, 0]`` (people write degrees as 180, 90, 21.5);
- in a radians file, a vector with a value beyond one turn (|v| > 2π), e.g. ``rpy: [180, 0,
  0]``: an orientation silently wraps around, a joint value fails only its limit.

Each gets a warning with the vector converted, the likely fix.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterator
from typing import Any

from paci_cli.errors import Diagnostic
from paci_cli.spec.load import LoadedTask

TURN = 2.0 * math.pi
"""One turn [rad]."""

ANGLE_KEYS = ("rpy", "joints", "home")
"""Keys whose value is a vector of angles in the file's unit."""


def _angle_vectors(node: Any, path: tuple[str | int, ...] = ()) -> Iterator[tuple[Any, ...]]:
    """Yield (path, values) of every angle vector under ``node`` of the merged source data."""
    if isinstance(node, dict):
        for key, value in node.items():
            here = (*path, key)
            numbers = isinstance(value, list) and value and all(_is_number(v) for v in value)
            if key in ANGLE_KEYS and numbers:
                yield here, [float(v) for v in value]
            else:
                yield from _angle_vectors(value, here)
    elif isinstance(node, list):
        for i, item in enumerate(node):
            yield from _angle_vectors(item, (*path, i))


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def looks_like_radians(values: list[float]) -> bool:
    """Radian-sized: within one turn, and some non-zero value is not a whole number."""
    nonzero = [v for v in values if abs(v) > 1e-9]
    return (
        bool(nonzero)
        and max(abs(v) for v in nonzero) <= TURN + 1e-9
        and any(abs(v - round(v)) > 1e-6 for v in nonzero)
    )


def looks_like_degrees(values: list[float]) -> bool:
    """Degree-sized for a radians file: some value beyond one turn."""
    return any(abs(v) > TURN + 1e-9 for v in values)


def _show(values: list[float]) -> str:
    return "[" + ", ".join(f"{v:.4g}" for v in values) + "]"


def check_angle_units(loaded: LoadedTask) -> list[Diagnostic]:
    """Warn about angle vectors that look written in the other unit (see the module doc)."""
    degrees_file = loaded.task.units.angles == "deg"
    out: list[Diagnostic] = []
    for path, values in _angle_vectors(loaded.data):
        name = str(path[-1])
        if degrees_file and looks_like_radians(values):
            message = (
                f"{name} {_show(values)} looks like radians, but this file's angles are in degrees"
            )
            hint = (
                f"in degrees: {_show([math.degrees(v) for v in values])}; or, if every "
                "angle of the file is in radians, drop `units: {angles: deg}`"
            )
        elif not degrees_file and looks_like_degrees(values):
            largest = max(values, key=abs)
            message = (
                f"{name} {_show(values)} looks like degrees, but this file's angles are in "
                f"radians ({largest:g} rad is {abs(largest) / TURN:.1f} turns)"
            )
            hint = (
                f"in radians: {_show([math.radians(v) for v in values])}; or, if every "
                "angle of the file is in degrees, add `units: {angles: deg}`"
            )
        else:
            continue
        warning = loaded.diagnostic(path, "angle-units", message, hint)
        out.append(dataclasses.replace(warning, severity="warning"))
    return out
