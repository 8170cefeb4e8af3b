"""What a trial is judged by: its metrics, the objectives among them, and constraints.

A trial's metrics come from its execution rows (the sweep's rows: every trace × repeat):

- ``time``: mean execution time of the completed executions [s] (minimise);
- ``time_p95``: their 95th percentile (linear interpolation) [s] (minimise);
- ``min_separation``: the smallest separation of any execution [m] (maximise);
- ``failsafe_rate``: the fraction of executions that ended in fail-safe [-] (minimise);
- ``margin``: t - S_p, the reaction distance's margin to the ISO/TS 15066 protective
  separation distance [m] (maximise; see docs/separation.md);
- ``stopped_time``: mean time stopped for the operator per execution [s] (minimise).

Constraints: ``no_failsafe`` (no execution ends in fail-safe), ``t>=S_p`` (margin >= 0), or
``METRIC<=X`` / ``METRIC>=X``. Optuna's convention is kept: a constraint value <= 0 is met.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from paci_cli.errors import Diagnostic, UserError

METRICS: dict[str, tuple[str, str]] = {
    "time": ("minimize", "mean execution time of the completed executions [s]"),
    "time_p95": ("minimize", "95th percentile of the completed executions' times [s]"),
    "min_separation": ("maximize", "smallest separation of any execution [m]"),
    "failsafe_rate": ("minimize", "fraction of executions ending in fail-safe [-]"),
    "margin": ("maximize", "t - S_p, margin to the ISO/TS 15066 protective distance [m]"),
    "stopped_time": ("minimize", "mean time stopped for the operator per execution [s]"),
    "alert_time": ("minimize", "mean time inside the alert distance per execution [s]"),
}
"""Every metric: its direction as an objective and its definition."""

FAILING = ("failed", "timeout", "stalled")
"""Execution statuses that fail their trial (a fail-safe is a result, not a failure)."""


def option_error(
    option: str, message: str, position: int = 0, col: int = 0, hint: str | None = None
) -> UserError:
    """A ``tune-space`` error of ``option`` at its ``position``-th use, column ``col``."""
    line, column = (position, max(col, 1)) if position > 0 else (0, 0)
    return UserError(message, [Diagnostic(option, line, column, "tune-space", message, hint)])


def _unknown(option: str, name: str, position: int, col: int) -> UserError:
    import difflib

    near = difflib.get_close_matches(name, list(METRICS), n=2, cutoff=0.5)
    hint = f"did you mean {' or '.join(near)}?" if near else "one of " + ", ".join(METRICS)
    return option_error(option, f"{option} {name!r}: unknown metric", position, col, hint)


def parse_objectives(texts: Sequence[str]) -> list[str]:
    """The ``--objective`` names, checked (at least one, none twice).

    Raises:
        UserError: an unknown or repeated objective, located at ``--objective:K:1``.
    """
    if not texts:
        raise option_error("--objective", "give at least one --objective (e.g. time)")
    out: list[str] = []
    for k, text in enumerate(texts, start=1):
        name = text.strip()
        if name not in METRICS:
            raise _unknown("--objective", name, k, 1)
        if name in out:
            raise option_error("--objective", f"--objective {name!r} is given twice", k, 1)
        out.append(name)
    return out


@dataclass(frozen=True, slots=True)
class Constraint:
    """``metric <= bound`` or ``metric >= bound`` (``no_failsafe``: failsafe_rate <= 0)."""

    metric: str
    op: str
    bound: float
    text: str
    position: int

    def value(self, metrics: dict[str, float]) -> float:
        """Optuna's constraint value: <= 0 when met (inf when the metric is unknown)."""
        m = metrics.get(self.metric, math.nan)
        if not math.isfinite(m):
            return math.inf
        return m - self.bound if self.op == "<=" else self.bound - m


_CONSTRAINT = re.compile(r"^\s*([A-Za-z_0-9]+)\s*(<=|>=)\s*(\S+)\s*$")


def parse_constraints(texts: Sequence[str]) -> list[Constraint]:
    """The ``--constraint`` values: ``no_failsafe``, ``t>=S_p``, ``METRIC<=X``, ``METRIC>=X``.

    Raises:
        UserError: a malformed, unknown, repeated or contradictory constraint (located at
            ``--constraint:K:COL``).
    """
    out: list[Constraint] = []
    for k, text in enumerate(texts, start=1):
        compact = text.replace(" ", "")
        if compact in ("no_failsafe", "no-failsafe"):
            c = Constraint("failsafe_rate", "<=", 0.0, text, k)
        elif compact in ("t>=S_p", "t>=s_p"):
            c = Constraint("margin", ">=", 0.0, text, k)
        else:
            match = _CONSTRAINT.match(text)
            if match is None:
                raise option_error(
                    "--constraint",
                    f"--constraint {text!r}: expected no_failsafe, t>=S_p or METRIC<=X / METRIC>=X",
                    k,
                    1,
                )
            name, op, bound = match.groups()
            if name not in METRICS:
                raise _unknown("--constraint", name, k, text.find(name) + 1)
            try:
                value = float(bound)
            except ValueError:
                value = math.nan
            if not math.isfinite(value):
                raise option_error(
                    "--constraint",
                    f"--constraint {text!r}: {bound!r} is not a finite number",
                    k,
                    text.rfind(bound) + 1,
                )
            c = Constraint(name, op, value, text, k)
        _check_contradiction(c, out)
        out.append(c)
    return out


def _check_contradiction(new: Constraint, earlier: list[Constraint]) -> None:
    def refuse(message: str) -> UserError:
        return option_error(
            "--constraint", f"--constraint {new.text!r}: {message}", new.position, 1
        )

    if new.metric == "failsafe_rate" and (
        (new.op == "<=" and new.bound < 0) or (new.op == ">=" and new.bound > 1)
    ):
        raise refuse("a fail-safe rate lies between 0 and 1: no trial can meet this")
    lows = [c.bound for c in [*earlier, new] if c.metric == new.metric and c.op == ">="]
    highs = [c.bound for c in [*earlier, new] if c.metric == new.metric and c.op == "<="]
    if lows and highs and max(lows) > min(highs):
        raise refuse(
            f"contradicts another constraint: {new.metric} >= {max(lows):g} and <= {min(highs):g}"
        )


def metrics_of(rows: Sequence[dict[str, Any]], margin: float) -> dict[str, float]:
    """A trial's metrics from its execution rows (sorted by repeat for same-bytes sums).

    Args:
        rows: the trial's execution rows.
        margin: t - S_p of the trial's parameters [m].
    """
    ordered = sorted(rows, key=lambda r: int(r["repeat"]))
    times = [float(r["execution_time"]) for r in ordered if r["status"] == "completed"]
    separations = [float(r["min_separation"]) for r in ordered]
    separations = [s for s in separations if math.isfinite(s)]
    stopped = [float(r["stopped_time"]) for r in ordered]
    stopped = [s for s in stopped if math.isfinite(s)]
    alerted = [float(r.get("alert_time", math.nan)) for r in ordered]  # older rows: absent
    alerted = [a for a in alerted if math.isfinite(a)]
    n = len(ordered)
    return {
        "time": round(math.fsum(times) / len(times), 6) if times else math.nan,
        "time_p95": round(float(np.percentile(times, 95)), 6) if times else math.nan,
        "min_separation": round(min(separations), 6) if separations else math.inf,
        "failsafe_rate": round(sum(r["status"] == "failsafe" for r in ordered) / n, 6)
        if n
        else math.nan,
        "margin": round(margin, 6),
        "stopped_time": round(math.fsum(stopped) / len(stopped), 6) if stopped else math.nan,
        "alert_time": round(math.fsum(alerted) / len(alerted), 6) if alerted else math.nan,
    }


def failure_of(rows: Sequence[dict[str, Any]], needs_time: bool) -> str | None:
    """Why a trial failed (None: it did not).

    A trial fails when an execution failed, timed out or stalled, or (``needs_time``: a time
    objective) when none completed.
    """
    bad = [r for r in sorted(rows, key=lambda r: int(r["repeat"])) if r["status"] in FAILING]
    if bad:
        first = bad[0]
        return (
            f"{len(bad)} of {len(rows)} executions {first['status']}; repeat {first['repeat']}: "
            f"{first['reason'] or 'no reason given'}"
        )
    if needs_time and not any(r["status"] == "completed" for r in rows):
        return f"none of {len(rows)} executions completed (all ended in fail-safe)"
    return None
