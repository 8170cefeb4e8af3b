"""The search space of a tuning study: ``--space NAME=LOW:HIGH[:log]`` or ``NAME=V1,V2,...``.

Names are those of ``paci sweep --grid`` (``d``, ``R``, ``t``, ``emergency_distance``,
``alert_distance`` [m], ``costs.CONTROLLER.base|dist|delay``, ``horizon`` [s], the prediction
horizon: docs/prediction.md); ``CONTROLLER.TERM`` is short for
``costs.CONTROLLER.TERM``. A range is searched continuously (``log``: on a log scale), a list
of values as a choice. Every corner of the space is checked as a grid point before anything
runs (the distance rules are linear, so the corners bound the whole box). Diagnostics name the
option as ``--space:K:COL``: the K-th ``--space``, column COL of its value.
"""

from __future__ import annotations

import difflib
import itertools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from paci_cli.errors import Diagnostic, UserError
from paci_cli.sweep.grid import (
    COST_TERMS,
    DISTANCE_NAMES,
    PREDICTION_NAMES,
    distances_of,
    refused_value,
)

if TYPE_CHECKING:
    from paci_cli.formats.distances import SafetyDistances

MAX_CHOICES = 1000
"""Most values of one ``--space`` list."""


def space_error(
    message: str, position: int = 0, col: int = 0, hint: str | None = None
) -> UserError:
    """A ``tune-space`` error at the ``position``-th ``--space`` (1-based), column ``col``."""
    line, column = (position, max(col, 1)) if position > 0 else (0, 0)
    return UserError(message, [Diagnostic("--space", line, column, "tune-space", message, hint)])


@dataclass(frozen=True, slots=True)
class Parameter:
    """One searched parameter.

    Attributes:
        name: the parameter (``costs.X.Y`` spelled out).
        low, high: the range [m or the coefficient's unit] (a choice: its smallest and largest).
        log: search the range on a log scale.
        choices: the values of a choice, or None for a range.
        text: the ``--space`` value as given.
        position: which ``--space`` it came from (1-based).
    """

    name: str
    low: float
    high: float
    log: bool = False
    choices: tuple[float, ...] | None = None
    text: str = ""
    position: int = 0

    def distribution(self) -> Any:
        """The Optuna distribution of this parameter."""
        from optuna.distributions import CategoricalDistribution, FloatDistribution

        if self.choices is not None:
            return CategoricalDistribution(list(self.choices))
        return FloatDistribution(self.low, self.high, log=self.log)

    @property
    def corners(self) -> tuple[float, ...]:
        """The extreme values [m or the coefficient's unit]."""
        return (self.low, self.high)


def known_names(controllers: set[str]) -> list[str]:
    """Every parameter name a space may search for segments using ``controllers``."""
    costs = [f"costs.{c}.{t}" for c in sorted(controllers) for t in COST_TERMS]
    return [*DISTANCE_NAMES, *PREDICTION_NAMES, *costs]


def parse_parameter(text: str, position: int, controllers: set[str]) -> Parameter:
    """Parse one ``--space`` value.

    Args:
        text: ``NAME=LOW:HIGH``, ``NAME=LOW:HIGH:log`` or ``NAME=V1,V2,...``.
        position: which ``--space`` it is (1-based).
        controllers: the controllers of the tuned segments' behaviours.

    Raises:
        UserError: a malformed value, an unknown parameter (with the nearest names), an empty
            range, or a value a task file refuses; located at ``--space:position:column``.
    """
    name, sep, spec = text.partition("=")
    stripped = name.strip()
    value_col = len(name) + 2

    def error(message: str, col: int = 1, hint: str | None = None) -> UserError:
        return space_error(f"--space {text!r}: {message}", position, col, hint)

    if not sep or not stripped or not spec:
        raise error("expected NAME=LOW:HIGH, NAME=LOW:HIGH:log or NAME=V1,V2,...")
    parts = stripped.split(".")
    full = f"costs.{stripped}" if len(parts) == 2 else stripped
    names = known_names(controllers)
    if full not in names:
        near = difflib.get_close_matches(full, names, n=3, cutoff=0.5)
        near += [n for n in names if n.endswith("." + stripped) and n not in near]
        hint = f"did you mean {' or '.join(near)}?" if near else None
        if hint is None:
            hint = "use d, R, t, emergency_distance, alert_distance, horizon or CONTROLLER.TERM"
        raise error(f"unknown parameter {stripped!r}", text.find(stripped) + 1, hint)
    if ":" in spec:
        fields = spec.split(":")
        if len(fields) not in (2, 3) or (len(fields) == 3 and fields[2].strip() != "log"):
            raise error("expected LOW:HIGH or LOW:HIGH:log", value_col)
        low = _number(text, fields[0], value_col, position)
        high_col = value_col + len(fields[0]) + 1
        high = _number(text, fields[1], high_col, position)
        if not low < high:
            raise error(
                f"empty range: LOW {low:g} must be below HIGH {high:g}",
                value_col,
                "give one value as a list (NAME=V) to fix a parameter",
            )
        log = len(fields) == 3
        if log and low <= 0:
            raise error("a log range needs LOW > 0", value_col)
        values: tuple[float, ...] = (low, high)
        cols = [value_col, high_col]
        param = Parameter(full, low, high, log, None, text, position)
    else:
        items = spec.split(",")
        if len(items) > MAX_CHOICES:
            raise error(f"{len(items)} values; a list has at most {MAX_CHOICES}", value_col)
        cols = list(itertools.accumulate([value_col] + [len(i) + 1 for i in items[:-1]]))
        values = tuple(_number(text, v, c, position) for v, c in zip(items, cols, strict=True))
        if len(set(values)) != len(values):
            raise error("a value is listed twice", value_col)
        param = Parameter(full, min(values), max(values), False, values, text, position)
    for value, col in zip(values, cols, strict=False):
        problem = refused_value(full, value)
        if problem is not None:
            raise error(problem, col)
    return param


def _number(text: str, item: str, col: int, position: int) -> float:
    try:
        value = float(item)
    except ValueError:
        raise space_error(
            f"--space {text!r}: {item.strip()!r} is not a number", position, col
        ) from None
    if not math.isfinite(value):
        raise space_error(f"--space {text!r}: values must be finite numbers", position, col)
    return value


class Space:
    """The searched parameters, in command-line order.

    Raises:
        UserError: no parameter, a parameter given twice, or d, R and t all given.
    """

    def __init__(self, parameters: list[Parameter]) -> None:
        if not parameters:
            raise space_error("give at least one --space NAME=LOW:HIGH")
        names = [p.name for p in parameters]
        for k, p in enumerate(parameters):
            if p.name in names[:k]:
                raise space_error(
                    f"--space {p.text!r}: {p.name!r} is already searched by another --space",
                    p.position,
                )
        if {"d", "R", "t"} <= set(names):
            last = max(
                (p for p in parameters if p.name in ("d", "R", "t")), key=lambda p: p.position
            )
            raise space_error("give two of d, R and t (t = R + d)", last.position)
        self.parameters = parameters

    @classmethod
    def parse(cls, texts: list[str], controllers: set[str]) -> Space:
        """The space of the ``--space`` values."""
        return cls([parse_parameter(t, k + 1, controllers) for k, t in enumerate(texts)])

    @property
    def names(self) -> list[str]:
        """The searched parameters."""
        return [p.name for p in self.parameters]

    def distributions(self) -> dict[str, Any]:
        """{name: Optuna distribution}."""
        return {p.name: p.distribution() for p in self.parameters}

    def check(self, bases: list[SafetyDistances]) -> None:
        """Refuse a space holding points a task file refuses (checked at its corners).

        Args:
            bases: the distances of every tuned segment, from the plan.

        Raises:
            UserError: a corner with d <= 0, an emergency distance not below t or an alert
                distance below t, located at the ``--space`` options concerned.
        """
        for corner in itertools.product(*(p.corners for p in self.parameters)):
            point = dict(zip(self.names, corner, strict=True))
            for base in bases:
                try:
                    distances_of(point, base)
                except UserError as exc:
                    message = str(exc.diagnostics[0].message if exc.diagnostics else exc)
                    involved = [p for p in self.parameters if p.name in DISTANCE_NAMES]
                    where = max((p.position for p in involved), default=0)
                    raise space_error(
                        f"the space reaches a point a task file refuses: {message}",
                        where,
                        1,
                        "narrow the ranges so that t > R, t > emergency and alert >= t everywhere"
                        " (search d and R: t = R + d keeps t > R)",
                    ) from None

    def reaction_range(self, base: SafetyDistances) -> tuple[float, float]:
        """The smallest and largest reaction distance t of the space [m]."""
        ts = [
            distances_of(dict(zip(self.names, c, strict=True)), base).reaction
            for c in itertools.product(*(p.corners for p in self.parameters))
        ]
        return min(ts), max(ts)
