"""The paper's Fig. 11: mean execution time against R, one curve per d."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any


def plot_sweep(summary: list[dict[str, Any]], out: Path, title: str) -> list[Path]:
    """Write ``out.png`` and ``out.svg``; points whose t is below S_p are drawn hollow."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.0, 4.5), dpi=120)  # object API: no global backend switch
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    by_d: dict[float, list[dict[str, Any]]] = {}
    for row in summary:
        by_d.setdefault(round(float(row.get("d", math.nan)), 6), []).append(row)
    for d, rows in sorted(by_d.items()):
        rows = sorted(rows, key=lambda r: float(r.get("R", 0.0)))
        xs = [float(r.get("R", 0.0)) for r in rows]
        ys = [float(r["mean_time"]) for r in rows]
        err = [
            (float(r["mean_time"]) - float(r["ci95_low"]))
            if not math.isnan(float(r["ci95_low"]))
            else 0.0
            for r in rows
        ]
        (line,) = ax.plot(xs, ys, "-", label=f"d = {d:g} m")
        ax.errorbar(xs, ys, yerr=err, fmt="none", ecolor=line.get_color(), capsize=2, alpha=0.6)
        for x, y, r in zip(xs, ys, rows, strict=True):
            below = str(r.get("below_sp", "False")) == "True"
            ax.plot(
                [x],
                [y],
                "o",
                color=line.get_color(),
                markerfacecolor="none" if below else line.get_color(),
            )
    ax.set_xlabel("inflation radius R [m]")
    ax.set_ylabel("mean execution time [s]")
    ax.set_title(title + "\n(hollow: reaction distance t below the ISO/TS 15066 S_p)", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    paths = [out.with_suffix(".png"), out.with_suffix(".svg")]
    for path in paths:
        tmp = path.with_name(f".{path.name}.tmp")
        fig.savefig(tmp, format=path.suffix[1:])
        tmp.replace(path)
    return paths
