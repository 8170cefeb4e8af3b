"""How ``paci tune`` shows a study: the Pareto front, the best trade-offs, every trial."""

from __future__ import annotations

import json
from dataclasses import asdict
from typing import TYPE_CHECKING

from rich.console import Console
from rich.table import Table

if TYPE_CHECKING:
    from paci_cli.tune.analysis import Findings, TrialRow

UNITS = {
    "time": "s",
    "time_p95": "s",
    "min_separation": "m",
    "failsafe_rate": "-",
    "margin": "m",
    "stopped_time": "s",
}


def _number(value: object) -> str:
    if value is None:
        return "–"
    x = float(str(value))
    return "–" if x != x else f"{x:.4g}"


def _table(title: str, rows: list[TrialRow], found: Findings) -> Table:
    params = sorted({p for r in rows for p in r.params}, key=lambda p: (p not in "dRt", p))
    metrics = [*found.objectives, *(m for m in ("failsafe_rate",) if m not in found.objectives)]
    table = Table(title=title, title_justify="left")
    for column in ("trial", "state", *params, *(f"{m} [{UNITS[m]}]" for m in metrics)):
        table.add_column(column, justify="right")
    for row in rows:
        state = row.state if row.feasible or row.state != "complete" else "infeasible"
        table.add_row(
            str(row.number),
            state,
            *(_number(row.params.get(p)) for p in params),
            *(_number(row.metrics.get(m)) for m in metrics),
        )
    return table


def print_findings(
    found: Findings, every: bool = False, limit: int | None = None, console: Console | None = None
) -> None:
    """The front (or every trial), the best trade-offs, failed trials with their reasons."""
    if console is None:
        console = Console(highlight=False, markup=False)
        if not console.is_terminal:
            console = Console(highlight=False, markup=False, width=120)
    counts: dict[str, int] = {}
    for row in found.trials:
        counts[row.state] = counts.get(row.state, 0) + 1
    shown = ", ".join(f"{n} {state}" for state, n in sorted(counts.items())) or "no trials"
    console.print(
        f"study {found.name}: {shown}; objectives {', '.join(found.objectives)}"
        + (f"; constraints {', '.join(found.constraints)}" if found.constraints else "")
    )
    if every:
        console.print(_table("every trial", found.trials, found))
    else:
        ordered = sorted(found.front, key=lambda r: (r.values, r.number))
        front = ordered if limit is None else ordered[:limit]
        more = f" (first {limit} of {len(found.front)})" if len(front) < len(found.front) else ""
        console.print(_table(f"Pareto front: {len(found.front)} trials{more}", front, found))
    for label, row in found.best.items():
        what = "balanced trade-off" if label == "balanced" else f"best {label}"
        values = ", ".join(
            f"{o} {_number(v)} {UNITS[o]}"
            for o, v in zip(found.objectives, row.values, strict=True)
        )
        params = " ".join(f"{k}={v:.4g}" for k, v in row.params.items())
        console.print(f"{what}: trial {row.number} ({params}): {values}")
    for row in found.trials:
        if row.state == "failed":
            console.print(f"trial {row.number} failed: {row.reason}")


def findings_json(found: Findings) -> str:
    """The findings as JSON (trials, front numbers, best trade-offs)."""
    return json.dumps(
        {
            "study": found.name,
            "objectives": found.objectives,
            "constraints": found.constraints,
            "front": [r.number for r in found.front],
            "best": {k: r.number for k, r in found.best.items()},
            "trials": [asdict(r) for r in found.trials],
        },
        indent=2,
    )
