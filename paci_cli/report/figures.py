"""Run plots (matplotlib, object API): cumulative time, controller costs, separation.

Cumulative time per segment is the paper's Fig. 8, the controller costs over a segment its
Fig. 9; the separation plot marks each segment's t and R.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np


@dataclass
class RunData:
    """A run directory read back."""

    name: str
    path: Path
    summary: dict[str, Any]
    telemetry: dict[str, list[Any]]
    events: list[dict[str, Any]]


def read_run(path: Path) -> RunData:
    """Read a run directory (checked by :func:`paci_cli.run.directory.read_run_directory`).

    Raises:
        UserError: a file is missing, unreadable or inconsistent.
    """
    from paci_cli.run.directory import read_run_directory

    run = read_run_directory(path)
    return RunData(
        run.name or str(path),
        path,
        run.summary.model_dump(mode="json", by_alias=True),
        dict(run.telemetry),
        [e.model_dump(mode="json") for e in run.events],
    )


def _floats(values: list[str]) -> list[float]:
    return [float(v) if v not in ("", None) else math.nan for v in values]


def _figure(width: float = 7.5, height: float = 4.2) -> Any:
    """A figure and its axes [in]; matplotlib's object API, so no global backend switch."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=110)
    FigureCanvasAgg(fig)
    return fig, fig.add_subplot()


def _legend(ax: Any) -> None:
    """The legend beside the axes, where it hides no data."""
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)


def _save(fig: Any, out: Path) -> Path:
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.name}.tmp")
    fig.tight_layout()
    fig.savefig(tmp, format="png")
    tmp.replace(out)
    return out


def cumulative_time(runs: list[RunData], out: Path) -> Path:
    """Fig. 8: cumulative execution time at the end of each segment, one line per run."""
    fig, ax = _figure()
    ids: list[str] = []
    for run in runs:
        segments = run.summary["segments"]
        for s in segments:
            if s["id"] not in ids:
                ids.append(s["id"])
        xs = [ids.index(s["id"]) + 1 for s in segments]
        ax.plot(xs, [s["end"] for s in segments], marker="o", markersize=3, label=run.name)
    ax.set_xlabel("segment")
    ax.set_ylabel("cumulative execution time [s]")
    ax.set_xticks(range(1, len(ids) + 1))
    ax.grid(True, alpha=0.3)
    _legend(ax)
    ax.set_title("cumulative execution time per segment", fontsize=10)
    return _save(fig, out)


def controller_costs(run: RunData, segment: str, out: Path) -> Path:
    """Fig. 9: every controller's cost over one segment, switches as vertical lines."""
    fig, ax = _figure()
    t = _floats(run.telemetry.get("time", []))
    rows = [i for i, s in enumerate(run.telemetry.get("segment", [])) if s == segment]
    if rows:
        start = t[rows[0]]
        names = [c.removeprefix("cost_") for c in run.telemetry if c.startswith("cost_")]
        for name in names:
            values = _floats([run.telemetry[f"cost_{name}"][i] for i in rows])
            if all(math.isnan(v) for v in values):
                continue
            ax.plot([t[i] - start for i in rows], values, label=name)
        switches = [e for e in run.events if e["segment"] == segment and e["type"] == "switch"]
        for event in switches:
            ax.axvline(event["time"] - start, color="k", linestyle=":", linewidth=1)
            ax.annotate(
                f" → {event['to']}",
                (event["time"] - start, ax.get_ylim()[1] * 0.97),
                fontsize=8,
                va="top",
            )
    ax.set_xlabel(f"time in segment {segment} [s]")
    ax.set_ylabel("cost")
    top = max(
        (float(np.nanmax(line.get_ydata())) for line in ax.get_lines() if len(line.get_ydata())),
        default=1.0,
    )
    ax.set_ylim(0, min(float(top) * 1.1 + 0.1, 10.0))
    ax.grid(True, alpha=0.3)
    _legend(ax)
    ax.set_title(f"{run.name}: controller costs over {segment}", fontsize=10)
    return _save(fig, out)


def separation(run: RunData, out: Path) -> Path:
    """Separation over time, with each segment's reaction distance t and inflation R."""
    fig, ax = _figure(8.5, 4.0)
    t = _floats(run.telemetry.get("time", []))
    distance = _floats(run.telemetry.get("separation", []))
    ax.plot(t, distance, linewidth=1, label="separation")
    levels = [0.0]
    first = True
    for s in run.summary["segments"]:
        if s.get("behavior") == "human_contact":
            continue
        label_t, label_r = ("t", "R") if first else (None, None)
        levels += [s["reaction_distance"], s["inflation_radius"]]
        ax.hlines(s["reaction_distance"], s["start"], s["end"], colors="tab:orange", label=label_t)
        ax.hlines(
            s["inflation_radius"],
            s["start"],
            s["end"],
            colors="tab:red",
            linestyles="--",
            label=label_r,
        )
        first = False
    ax.set_ylim(0, separation_top(distance, levels))
    ax.set_xlabel("time [s]")
    ax.set_ylabel("minimum robot-human separation [m]")
    ax.grid(True, alpha=0.3)
    _legend(ax)
    ax.set_title(f"{run.name}: separation over time", fontsize=10)
    return _save(fig, out)


def separation_top(distances: list[float], levels: list[float]) -> float:
    """Top of the separation axis [m]: above every sample and every t and R, none clipped."""
    finite = [d for d in [*distances, *levels] if math.isfinite(d)]
    return 1.08 * max(finite) if finite and max(finite) > 0 else 1.0


def busiest_segment(runs: list[RunData]) -> str:
    """The segment with the most stops and switches across runs (the one worth a Fig. 9)."""
    score: dict[str, int] = {}
    for run in runs:
        for s in run.summary["segments"]:
            score[s["id"]] = score.get(s["id"], 0) + s["stops"] + 2 * len(s["switches"])
    if not score:
        return ""
    return max(score, key=lambda k: score[k])


def check_segment(runs: list[RunData], segment: str) -> None:
    """Refuse a ``--segment`` that none of the runs has, with the closest id as a hint.

    Raises:
        UserError: no run has the segment.
    """
    ids = list(dict.fromkeys(s["id"] for run in runs for s in run.summary["segments"]))
    if segment in ids:
        return
    from paci_cli.errors import Diagnostic, UserError
    from paci_cli.registry import did_you_mean

    close = did_you_mean(segment, ids)
    hint = f"did you mean '{close}'?" if close else "segments: " + ", ".join(ids)
    message = f"--segment {segment}: no run has a segment '{segment}'"
    raise UserError(message, [Diagnostic("--segment", 0, 0, "run-option", message, hint)])
