"""What a study found: its trials as rows, the Pareto front, the best trade-offs.

The front holds the complete trials that meet every constraint and that no other such trial
dominates (better or equal in every objective, better in one). The best trade-offs are, per
objective, the front's best trial, and the balanced one: the front trial nearest the ideal
point once every objective is scaled to [0, 1] over the front (ties: the lowest number).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from paci_cli.tune.objectives import METRICS
from paci_cli.tune.storage import CONFIG_KEY

if TYPE_CHECKING:
    import optuna


@dataclass(frozen=True)
class TrialRow:
    """One trial as ``paci tune show`` lists it.

    Attributes:
        number: the trial's number in the study.
        state: ``complete``, ``failed`` or ``running``.
        params: its parameters [m or the coefficient's unit].
        metrics: every metric of its executions (see :mod:`paci_cli.tune.objectives`).
        values: its objective values (empty unless complete).
        feasible: it meets every constraint.
        reason: why it failed ("" unless failed).
    """

    number: int
    state: str
    params: dict[str, float]
    metrics: dict[str, float | None]
    values: tuple[float, ...]
    feasible: bool
    reason: str


@dataclass(frozen=True)
class Findings:
    """A study's trials, objectives, Pareto front and best trade-offs."""

    name: str
    objectives: list[str]
    constraints: list[str]
    trials: list[TrialRow]
    front: list[TrialRow]
    best: dict[str, TrialRow]
    """{objective: the front's best trial, and "balanced": the front's balanced trial}."""


def _state(trial: optuna.trial.FrozenTrial) -> str:
    return {"COMPLETE": "complete", "FAIL": "failed", "RUNNING": "running"}.get(
        trial.state.name, trial.state.name.lower()
    )


def trial_row(trial: optuna.trial.FrozenTrial) -> TrialRow:
    """The row of one trial."""
    constraints = trial.user_attrs.get("paci_constraints", [])
    feasible = all(c is not None and float(c) <= 0 for c in constraints)
    return TrialRow(
        number=trial.number,
        state=_state(trial),
        params={k: float(v) for k, v in trial.params.items()},
        metrics=dict(trial.user_attrs.get("paci_metrics", {})),
        values=tuple(float(v) for v in trial.values) if trial.values is not None else (),
        feasible=feasible,
        reason=str(trial.user_attrs.get("paci_fail_reason", "")),
    )


def _signed(row: TrialRow, objectives: list[str]) -> tuple[float, ...]:
    """The values as costs (maximised objectives negated)."""
    return tuple(
        -v if METRICS[o][0] == "maximize" else v
        for o, v in zip(objectives, row.values, strict=True)
    )


def pareto_front(rows: list[TrialRow], objectives: list[str]) -> list[TrialRow]:
    """The feasible complete trials no other such trial dominates, by number."""
    pool = [r for r in rows if r.state == "complete" and r.feasible and r.values]
    costs = {r.number: _signed(r, objectives) for r in pool}

    def dominates(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
        return all(x <= y for x, y in zip(a, b, strict=True)) and a != b

    return [r for r in pool if not any(dominates(costs[o.number], costs[r.number]) for o in pool)]


def best_tradeoffs(front: list[TrialRow], objectives: list[str]) -> dict[str, TrialRow]:
    """Per objective the front's best trial, and ``balanced`` (see the module doc)."""
    if not front:
        return {}
    costs = {r.number: _signed(r, objectives) for r in front}
    out: dict[str, TrialRow] = {}
    for k, o in enumerate(objectives):
        out[o] = min(front, key=lambda r: (costs[r.number][k], r.number))
    lows = [min(c[k] for c in costs.values()) for k in range(len(objectives))]
    highs = [max(c[k] for c in costs.values()) for k in range(len(objectives))]

    def distance(row: TrialRow) -> float:
        scaled = [
            (c - lo) / (hi - lo) if hi > lo else 0.0
            for c, lo, hi in zip(costs[row.number], lows, highs, strict=True)
        ]
        return math.hypot(*scaled)

    out["balanced"] = min(front, key=lambda r: (round(distance(r), 12), r.number))
    return out


def findings(study: optuna.Study) -> Findings:
    """The trials, front and best trade-offs of a study made by ``paci tune``."""
    config = study.user_attrs.get(CONFIG_KEY, {})
    objectives = list(config.get("objectives", []))
    rows = [trial_row(t) for t in study.get_trials(deepcopy=False)]
    front = pareto_front(rows, objectives) if objectives else []
    return Findings(
        name=study.study_name,
        objectives=objectives,
        constraints=list(config.get("constraints", [])),
        trials=rows,
        front=front,
        best=best_tradeoffs(front, objectives),
    )


def describe_params(params: dict[str, Any]) -> str:
    """``d=0.05 R=0.1`` for tables (4 significant digits)."""
    return " ".join(f"{k}={v:.4g}" for k, v in params.items())
