"""The report's index.html: the plots with captions and every run's summary, with units."""

from __future__ import annotations

import html
from pathlib import Path

from paci_cli.io import atomic_write_text
from paci_cli.report.figures import RunData

STYLE = (
    "body{font-family:sans-serif;margin:2em;max-width:1100px;color:#222}"
    "table{border-collapse:collapse;font-size:13px;margin-bottom:2em}"
    "td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}"
    "td:first-child,th:first-child,td:nth-child(2),th:nth-child(2){text-align:left}"
    "figure{margin:1.5em 0}img{max-width:100%}"
    "figcaption{font-size:13px;color:#444;max-width:900px}"
)


def caption(image: Path, segment: str) -> str:
    """What a plot of the report shows, with its units (plain text)."""
    name = image.stem
    if name == "cumulative_time":
        return (
            "Cumulative execution time [s] at the end of each segment, one line per run (the "
            "paper's Fig. 8). Where the lines part, a run stopped, waited or went around."
        )
    if name.startswith("costs_"):
        return (
            f"{name.removeprefix('costs_')}: every controller's cost over segment "
            f"'{segment}' against the time in the segment [s] (the paper's Fig. 9): "
            "cost = base + dist / separation [m] + delay × time stopped [s]. Dotted lines: "
            "switches to the controller named; the cheapest controller runs."
        )
    if name.startswith("separation_"):
        return (
            f"{name.removeprefix('separation_')}: the minimum distance between the robot's "
            "and the operator's capsules [m] over the run's time [s], with each segment's "
            "reaction distance t (the robot reacts below it) and inflation radius R (the "
            "clearance a detour keeps). Gaps: no person sensed, or a wait."
        )
    return name


def index_html(
    runs: list[RunData],
    images: list[Path],
    replays: list[Path],
    out: Path,
    segment: str = "",
    pages: list[Path] | None = None,
) -> Path:
    """Write ``out`` (links are relative to its folder); ``segment`` is the cost plots' one.

    ``pages``: tuning studies' pages in the folder (Pareto front, history, importances).
    """
    parts = [
        "<!doctype html><html><head><meta charset='utf-8'><title>paci report</title>",
        f"<style>{STYLE}</style></head><body><h1>paci report</h1>",
    ]
    if runs:
        parts.append("<p>Runs: " + ", ".join(html.escape(r.name) for r in runs) + ".</p>")
    for image in images:
        text = html.escape(caption(image, segment))
        parts.append(
            f"<figure><img src='{html.escape(image.name)}' alt='{text}'>"
            f"<figcaption>{text}</figcaption></figure>"
        )
    if replays:
        parts.append(
            "<h2>3D replays</h2><p>The robot's collision capsules and the sensed operator's "
            "capsules at their real radii [m], frame by frame (play, or drag the time slider "
            "[s]). They load plotly.min.js from this folder: send the folder whole.</p><ul>"
        )
        parts += [
            f"<li><a href='{html.escape(r.name)}'>{html.escape(r.stem)}</a></li>" for r in replays
        ]
        parts.append("</ul>")
    if pages:
        parts.append(
            "<h2>Tuning studies</h2><p>Each study's Pareto front, optimisation history and "
            "parameter importances (paci tune; Optuna's analyses).</p><ul>"
        )
        parts += [
            f"<li><a href='{html.escape(p.name)}'>{html.escape(p.stem)}</a></li>" for p in pages
        ]
        parts.append("</ul>")
    for run in runs:
        parts += _summary(run)
    parts.append("</body></html>")
    atomic_write_text(out, "\n".join(parts) + "\n")
    return out


def _summary(run: RunData) -> list[str]:
    s = run.summary
    rows = [
        f"<h2>{html.escape(run.name)}: {html.escape(str(s['status']))}, "
        f"{s['total_time']:.2f} s (nominal {s['nominal_time']:.2f} s)</h2>",
        "<table><tr><th>segment</th><th>behavior</th><th>start [s]</th><th>duration [s]</th>"
        "<th>nominal [s]</th><th>stops</th><th>switches (from→to @ time [s])</th>"
        "<th>min separation [m]</th></tr>",
    ]
    for seg in s["segments"]:
        switches = "; ".join(f"{w['from']}→{w['to']} @{w['time']:.2f}" for w in seg["switches"])
        sep = "-" if seg["min_separation"] is None else f"{seg['min_separation']:.3f}"
        rows.append(
            f"<tr><td>{html.escape(seg['id'])}</td><td>{html.escape(seg['behavior'])}</td>"
            f"<td>{seg['start']:.2f}</td><td>{seg['duration']:.2f}</td>"
            f"<td>{seg['nominal_duration']:.2f}</td><td>{seg['stops']}</td>"
            f"<td>{html.escape(switches)}</td><td>{sep}</td></tr>"
        )
    rows.append("</table>")
    return rows
