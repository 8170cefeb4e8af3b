"""Sweep grids: ``NAME=START:STOP:N`` or ``NAME=V1,V2,...`` axes and their cartesian product.

Names: ``d`` (clearance t - R), ``R`` (inflation radius), ``t`` (reaction distance),
``emergency_distance``, ``alert_distance`` [m], or a cost coefficient
``costs.CONTROLLER.base|dist|delay``. With ``d`` and ``R``, t = R + d (paper Fig. 10-11).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any

from paci_cli.errors import Diagnostic, UserError

DISTANCE_NAMES = ("d", "R", "t", "emergency_distance", "alert_distance")
COST_TERMS = ("base", "dist", "delay")


def _error(message: str, hint: str | None = None) -> UserError:
    return UserError(message, [Diagnostic("--grid", 0, 0, "sweep-grid", message, hint)])


@dataclass(frozen=True, slots=True)
class Axis:
    """One swept parameter and its values."""

    name: str
    values: tuple[float, ...]


def parse_axis(text: str) -> Axis:
    """Parse ``NAME=START:STOP:N`` (N values, both ends included) or ``NAME=V1,V2,...``."""
    name, sep, spec = text.partition("=")
    name = name.strip()
    if not sep or not name or not spec:
        raise _error(f"--grid {text!r}: expected NAME=START:STOP:N or NAME=V1,V2,...")
    parts = name.split(".")
    if name not in DISTANCE_NAMES and not (
        len(parts) == 3 and parts[0] == "costs" and parts[2] in COST_TERMS
    ):
        raise _error(
            f"--grid {text!r}: unknown parameter {name!r}",
            "use d, R, t, emergency_distance, alert_distance or costs.CONTROLLER.base|dist|delay",
        )
    try:
        if ":" in spec:
            start_s, stop_s, n_s = spec.split(":")
            start, stop, n = float(start_s), float(stop_s), int(n_s)
            if n < 1:
                raise ValueError
            values = (
                tuple(start + (stop - start) * k / (n - 1) for k in range(n)) if n > 1 else (start,)
            )
        else:
            values = tuple(float(v) for v in spec.split(","))
    except ValueError:
        raise _error(
            f"--grid {text!r}: values must be numbers (START:STOP:N with N >= 1)"
        ) from None
    if not values or not all(math.isfinite(v) for v in values):
        raise _error(f"--grid {text!r}: values must be finite numbers")
    if name in DISTANCE_NAMES and min(values) <= 0:
        raise _error(f"--grid {text!r}: distances must be > 0 m")
    return Axis(name, tuple(round(v, 12) for v in values))


class Grid:
    """The cartesian product of the axes, in order (the last axis varies fastest)."""

    def __init__(self, axes: list[Axis]) -> None:
        names = [a.name for a in axes]
        if len(set(names)) != len(names):
            raise _error("a parameter appears in two --grid options")
        if {"d", "R", "t"} <= set(names):
            raise _error("give two of d, R and t (t = R + d)")
        self.axes = axes

    @property
    def names(self) -> list[str]:
        """The swept parameters."""
        return [a.name for a in self.axes]

    def points(self) -> list[dict[str, float]]:
        """Every grid point as {parameter: value}."""
        if not self.axes:
            return [{}]
        return [
            dict(zip(self.names, values, strict=True))
            for values in itertools.product(*(a.values for a in self.axes))
        ]


def distances_of(point: dict[str, float], base: dict[str, float]) -> dict[str, float]:
    """Resolve a point's reaction distance t, inflation R, emergency and alert distances [m].

    Args:
        point: the swept values.
        base: the plan's (reaction, inflation, emergency, alert) for the segment.

    Raises:
        UserError: d = t - R <= 0, or the emergency distance is not below t.
    """
    t, r = base["reaction"], base["inflation"]
    if "R" in point:
        r = point["R"]
    if "t" in point:
        t = point["t"]
    if "d" in point:
        t = r + point["d"] if "t" not in point else t
        if "t" in point:
            r = t - point["d"]
    emergency = point.get("emergency_distance", base["emergency"])
    alert = point.get("alert_distance", max(base["alert"], t))
    if t - r <= 0:
        raise _error(f"grid point {point}: d = t - R = {t - r:g} m must be > 0")
    if emergency >= t:
        raise _error(
            f"grid point {point}: the emergency distance {emergency:g} m is not below t = {t:g} m"
        )
    return {"reaction": t, "inflation": r, "emergency": emergency, "alert": alert}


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
