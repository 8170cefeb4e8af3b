"""The paper's Fig. 11: mean execution time against R, one curve per d, every execution counted.

Each marker is the mean over the point's completed executions with its 95 % interval (see
:mod:`paci_cli.sweep.stats`); beside it, ``completed/fail-safe/other``. Points with fewer than
:data:`~paci_cli.sweep.stats.MIN_COMPLETED` completed executions are hollow and have no
interval; points with none are crosses at the bottom of the axes.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

from paci_cli.sweep.stats import MIN_COMPLETED

_SVG_SALT = "paci-sweep"
"""Salt of the SVG's element ids: fixed, so the same summary gives the same SVG bytes."""


def _value(row: dict[str, Any], key: str) -> float:
    try:
        return float(row.get(key, math.nan))
    except (TypeError, ValueError):
        return math.nan


def plot_sweep(
    summary: list[dict[str, Any]], out: Path, title: str, parallel: bool = False
) -> list[Path]:
    """Write ``out.png`` and ``out.svg`` (atomically) and return their paths.

    Args:
        summary: the summary rows.
        out: the files' path without suffix.
        title: the figure's title.
        parallel: draw the SVG in a forked copy of this process while this one draws the
            PNG (only for a process with no other thread, such as the sweep's finisher).
    """
    fig = _figure(summary, title)
    out.parent.mkdir(parents=True, exist_ok=True)
    png, svg = out.with_suffix(".png"), out.with_suffix(".svg")
    if parallel and _save_aside(fig, svg):
        try:
            _save(fig, png)
        finally:
            _reap_aside(fig, svg)
    else:
        _save(fig, png)
        _save(fig, svg)
    return [png, svg]


def _figure(summary: list[dict[str, Any]], title: str) -> Any:
    """The figure of ``summary``, laid out."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.5, 4.8), dpi=120)  # object API: no global backend switch
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    by_d: dict[float, list[dict[str, Any]]] = {}
    for row in summary:
        by_d.setdefault(round(_value(row, "d"), 6), []).append(row)
    empty: list[tuple[float, Any, str]] = []
    for d, rows in sorted(by_d.items()):
        rows = sorted(rows, key=lambda r: _value(r, "R"))
        xs = [_value(r, "R") if "R" in r else float(r["point"]) for r in rows]
        ys = [_value(r, "mean_time") for r in rows]
        label = f"d = {d:g} m" if not math.isnan(d) else "mean time"
        (line,) = ax.plot(xs, ys, "-", label=label)
        colour = line.get_color()
        for x, y, r in zip(xs, ys, rows, strict=True):
            counts = f"{r['completed']}/{r['failsafe']}/{r['other']}"
            if math.isnan(y):
                empty.append((x, colour, counts))
                continue
            few = str(r.get("few", "False")) == "True"
            low, high = _value(r, "ci95_low"), _value(r, "ci95_high")
            if not few and not (math.isnan(low) or math.isnan(high)):
                ax.errorbar(
                    [x], [y], yerr=[[y - low], [high - y]], fmt="none", ecolor=colour, capsize=2
                )
            ax.plot([x], [y], "o", color=colour, markerfacecolor="none" if few else colour)
            ax.annotate(
                counts, (x, y), textcoords="offset points", xytext=(3, 3), fontsize=5, alpha=0.7
            )
    if empty:
        bottom = ax.get_ylim()[0]
        for k, (x, colour, counts) in enumerate(empty):
            name = "no completed execution" if k == 0 else "_nolegend_"
            ax.plot([x], [bottom], "x", color=colour, label=name)
            ax.annotate(counts, (x, bottom), textcoords="offset points", xytext=(3, 3), fontsize=5)
    ax.set_xlabel("inflation radius R [m]")
    ax.set_ylabel("mean execution time of completed executions [s]")
    ax.set_title(
        title + "\n(95 % BCa bootstrap intervals; labels: completed/fail-safe/other; hollow: "
        f"fewer than {MIN_COMPLETED} completed, no interval)",
        fontsize=8,
    )
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    # tight_layout leaves a placeholder layout engine, which makes every savefig draw the
    # whole figure once more without output; the layout is done, so no engine at all
    fig.set_layout_engine(None)
    return fig


def _save(fig: Any, path: Path) -> None:
    """Write ``fig`` to ``path`` (its suffix names the format) through a temporary file."""
    from matplotlib import rc_context

    tmp = path.with_name(f".{path.name}.tmp")
    with rc_context({"svg.hashsalt": _SVG_SALT}):  # SVG ids from the content, not random
        fig.savefig(tmp, format=path.suffix[1:], metadata=_metadata(path.suffix))
    tmp.replace(path)


_ASIDE: dict[int, int] = {}
"""Forked copies drawing a figure's SVG: pid by id of the figure."""


def _save_aside(fig: Any, path: Path) -> bool:
    """Start writing ``fig`` to ``path`` in a forked copy of this process; False if none."""
    try:
        pid = os.fork()
    except OSError:
        return False
    if pid == 0:  # the copy: write the file, report by the exit status, never return
        code = 1
        try:
            _save(fig, path)
            code = 0
        finally:
            os._exit(code)
    _ASIDE[id(fig)] = pid
    return True


def _reap_aside(fig: Any, path: Path) -> None:
    """Wait for the copy drawing ``fig``'s file, if any; write the file here if it failed."""
    pid = _ASIDE.pop(id(fig), None)
    if pid is None:
        return
    _, status = os.waitpid(pid, 0)
    if not (os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0):
        _save(fig, path)


def warm_up() -> None:
    """Draw a small figure in both formats into memory: fonts and caches loaded."""
    import io

    row: dict[str, Any] = {"point": 0, "d": 0.05, "R": 0.1, "mean_time": 1.0, "ci95_low": 0.9}
    row |= {"ci95_high": 1.1, "few": "False", "completed": 5, "failsafe": 0, "other": 0}
    fig = _figure([row], "warm-up")
    for suffix in (".png", ".svg"):
        fig.savefig(io.BytesIO(), format=suffix[1:], metadata=_metadata(suffix))


def _metadata(suffix: str) -> dict[str, Any]:
    """No creation date or software version in the files: the same summary, the same bytes."""
    if suffix == ".svg":
        return {"Date": None, "Creator": None}
    return {"Software": None}
