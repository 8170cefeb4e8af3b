"""Sweep grids: ``NAME=START:STOP:N`` or ``NAME=V1,V2,...`` axes and their cartesian product.

Names: ``d`` (clearance t - R), ``R`` (inflation radius), ``t`` (reaction distance),
``emergency_distance``, ``alert_distance`` [m], or a cost coefficient
``costs.CONTROLLER.base|dist|delay``, or ``horizon``, the prediction horizon [s] (0..10; with a
predictor, ``--predict`` or the task's: docs/prediction.md). With ``d`` and ``R``, t = R + d
(paper Fig. 10-11).

Grids are bounded before anything runs (:data:`MAX_AXIS_VALUES`, :data:`MAX_POINTS`), and a
value a task file would refuse (a distance <= 0, d <= 0, emergency >= t, alert < t, a negative
``dist`` or ``delay`` coefficient) is refused here too. Diagnostics name the ``--grid`` option
as ``--grid:K:COL``: the K-th ``--grid`` of the command line, column COL of its value.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any

from paci_cli.errors import Diagnostic, UserError
from paci_cli.formats.distances import SafetyDistances

DISTANCE_NAMES = ("d", "R", "t", "emergency_distance", "alert_distance")
COST_TERMS = ("base", "dist", "delay")
PREDICTION_NAMES = ("horizon",)
"""Swept prediction settings: the horizon [s] of every swept segment's predictor."""
MAX_HORIZON = 10.0
"""Longest horizon a task file accepts [s]."""

MAX_AXIS_VALUES = 1000
"""Most values one ``--grid`` axis may have."""

MAX_POINTS = 10_000
"""Most grid points a sweep may have (the product of its axes)."""


def grid_error(message: str, position: int = 0, col: int = 0, hint: str | None = None) -> UserError:
    """A ``sweep-grid`` error at the ``position``-th ``--grid`` (1-based), column ``col``."""
    line, column = (position, max(col, 1)) if position > 0 else (0, 0)
    return UserError(message, [Diagnostic("--grid", line, column, "sweep-grid", message, hint)])


@dataclass(frozen=True, slots=True)
class Axis:
    """One swept parameter and its values.

    Attributes:
        name: the parameter (see the module doc).
        values: its values, in order [m or the coefficient's unit].
        text: the ``--grid`` value as given.
        position: which ``--grid`` of the command line it came from (1-based; 0: unknown).
    """

    name: str
    values: tuple[float, ...]
    text: str = ""
    position: int = 0


def _column(text: str, part: str, after: int = 0) -> int:
    """1-based column of ``part`` in ``text`` (searching from ``after``)."""
    index = text.find(part, after)
    return index + 1 if index >= 0 else 1


def parse_axis(text: str, position: int = 0) -> Axis:
    """Parse ``NAME=START:STOP:N`` (N values, both ends included) or ``NAME=V1,V2,...``.

    Args:
        text: the ``--grid`` value.
        position: which ``--grid`` it is (1-based), for the diagnostics.

    Raises:
        UserError: a malformed axis, an unknown name, too many values, or a value a task file
            refuses; located at ``--grid:position:column``.
    """
    name, sep, spec = text.partition("=")
    stripped = name.strip()
    value_col = len(name) + 2

    def error(message: str, col: int = 1, hint: str | None = None) -> UserError:
        return grid_error(f"--grid {text!r}: {message}", position, col, hint)

    if not sep or not stripped or not spec:
        raise error("expected NAME=START:STOP:N or NAME=V1,V2,...")
    parts = stripped.split(".")
    is_cost = len(parts) == 3 and parts[0] == "costs" and parts[2] in COST_TERMS and bool(parts[1])
    if stripped not in DISTANCE_NAMES and stripped not in PREDICTION_NAMES and not is_cost:
        raise error(
            f"unknown parameter {stripped!r}",
            _column(text, stripped),
            "use d, R, t, emergency_distance, alert_distance, horizon or "
            "costs.CONTROLLER.base|dist|delay",
        )
    if ":" in spec:
        fields = spec.split(":")
        if len(fields) != 3:
            raise error("expected START:STOP:N", value_col)
        start = _number(text, fields[0], value_col, position)
        stop = _number(text, fields[1], value_col + len(fields[0]) + 1, position)
        count_col = value_col + len(fields[0]) + len(fields[1]) + 2
        try:
            n = int(fields[2])
        except ValueError:
            raise error(f"N must be a whole number >= 1, not {fields[2]!r}", count_col) from None
        if n < 1:
            raise error(f"N must be >= 1, not {n}", count_col)
        if n > MAX_AXIS_VALUES:
            raise error(
                f"{n} values; an axis has at most {MAX_AXIS_VALUES}",
                count_col,
                "a study of that size would not finish; sweep a coarser grid first",
            )
        values = (
            tuple(start + (stop - start) * k / (n - 1) for k in range(n)) if n > 1 else (start,)
        )
        columns = [value_col] * len(values)
    else:
        items = spec.split(",")
        if len(items) > MAX_AXIS_VALUES:
            raise error(f"{len(items)} values; an axis has at most {MAX_AXIS_VALUES}", value_col)
        cols = []
        offset = value_col
        for item in items:
            cols.append(offset)
            offset += len(item) + 1
        values = tuple(_number(text, v, c, position) for v, c in zip(items, cols, strict=True))
        columns = cols
    for value, col in zip(values, columns, strict=True):
        problem = refused_value(stripped, value)
        if problem is not None:
            raise error(problem, col)
    return Axis(stripped, tuple(round(v, 12) for v in values), text, position)


def _number(text: str, item: str, col: int, position: int) -> float:
    try:
        value = float(item)
    except ValueError:
        raise grid_error(
            f"--grid {text!r}: {item.strip()!r} is not a number", position, col
        ) from None
    if not math.isfinite(value):
        raise grid_error(f"--grid {text!r}: values must be finite numbers", position, col)
    return value


def refused_value(name: str, value: float) -> str | None:
    """Why a task file would refuse ``value`` for parameter ``name``, or None (grid and tune)."""
    if name in DISTANCE_NAMES and value <= 0:
        return f"distances must be > 0 m, not {value:g}"
    if name in PREDICTION_NAMES and not 0 <= value <= MAX_HORIZON:
        return f"the horizon must be within 0..{MAX_HORIZON:g} s, not {value:g}"
    if name.startswith("costs.") and name.endswith((".dist", ".delay")) and value < 0:
        return f"the {name.rsplit('.', 1)[1]} coefficient must be >= 0, not {value:g}"
    return None


class Grid:
    """The cartesian product of the axes, in order (the last axis varies fastest).

    Raises:
        UserError: a parameter given twice, d, R and t all given, or more than
            :data:`MAX_POINTS` points.
    """

    def __init__(self, axes: list[Axis]) -> None:
        names = [a.name for a in axes]
        for k, axis in enumerate(axes):
            if axis.name in names[:k]:
                raise grid_error(
                    f"--grid {axis.text!r}: {axis.name!r} is already swept by another --grid",
                    axis.position,
                )
        if {"d", "R", "t"} <= set(names):
            last = max((a for a in axes if a.name in ("d", "R", "t")), key=lambda a: a.position)
            raise grid_error("give two of d, R and t (t = R + d)", last.position)
        self.axes = axes
        size = self.size
        if size > MAX_POINTS:
            shape = " × ".join(str(len(a.values)) for a in axes)
            raise grid_error(
                f"the grid has {shape} = {size} points; a sweep has at most {MAX_POINTS}",
                axes[-1].position,
                hint="sweep a coarser grid first, then refine around what matters",
            )

    @classmethod
    def parse(cls, texts: list[str]) -> Grid:
        """The grid of the ``--grid`` values, in command-line order."""
        return cls([parse_axis(text, k + 1) for k, text in enumerate(texts)])

    @property
    def names(self) -> list[str]:
        """The swept parameters."""
        return [a.name for a in self.axes]

    @property
    def size(self) -> int:
        """The number of grid points."""
        return math.prod(len(a.values) for a in self.axes)

    def axis(self, name: str) -> Axis | None:
        """The axis sweeping ``name``, if any."""
        return next((a for a in self.axes if a.name == name), None)

    def points(self) -> list[dict[str, float]]:
        """Every grid point as {parameter: value}."""
        if not self.axes:
            return [{}]
        return [
            dict(zip(self.names, values, strict=True))
            for values in itertools.product(*(a.values for a in self.axes))
        ]


def distances_of(
    point: dict[str, float], base: SafetyDistances, grid: Grid | None = None
) -> SafetyDistances:
    """Resolve a point's reaction distance t, inflation R, emergency and alert distances [m].

    Args:
        point: the swept values.
        base: the plan's distances for the segment.
        grid: the grid the point belongs to (to locate diagnostics).

    Raises:
        UserError: d = t - R <= 0, the emergency distance not below t, or a swept alert
            distance below t.
    """
    t, r = base.reaction, base.inflation
    if "R" in point:
        r = point["R"]
    if "t" in point:
        t = point["t"]
    if "d" in point:
        if "t" in point:
            r = t - point["d"]
        else:
            t = r + point["d"]
    emergency = point.get("emergency_distance", base.emergency)
    alert = point.get("alert_distance", max(base.alert, t))

    def where(*names: str) -> int:
        axes = [grid.axis(n) for n in names] if grid is not None else []
        return max((a.position for a in axes if a is not None), default=0)

    shown = describe(point)
    if t - r <= 0:
        raise grid_error(
            f"grid point {shown}: d = t - R = {t - r:g} m must be > 0",
            where("d", "R", "t"),
            hint="the inflation radius must stay below the reaction distance (paper Fig. 10)",
        )
    if emergency >= t:
        raise grid_error(
            f"grid point {shown}: the emergency distance {emergency:g} m is not below t = {t:g} m",
            where("emergency_distance", "d", "R", "t"),
        )
    if alert < t:
        raise grid_error(
            f"grid point {shown}: the alert distance {alert:g} m is below t = {t:g} m",
            where("alert_distance", "d", "R", "t"),
            hint="the alert should sound before the robot has to stop",
        )
    return SafetyDistances(t, r, emergency, alert)


def cost_overrides(point: dict[str, float]) -> dict[str, dict[str, float]]:
    """{controller: {term: value}} from the point's ``costs.*`` parameters."""
    out: dict[str, dict[str, float]] = {}
    for name, value in point.items():
        if name.startswith("costs."):
            _, controller, term = name.split(".")
            out.setdefault(controller, {})[term] = value
    return out


def describe(point: dict[str, Any]) -> str:
    """``d=0.02 R=0.05`` for tables."""
    return " ".join(f"{k}={v:g}" for k, v in point.items())
