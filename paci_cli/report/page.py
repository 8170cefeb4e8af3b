"""The report's index.html: the plots and every run's summary, side by side."""

from __future__ import annotations

import html
from pathlib import Path

from paci_cli.io import atomic_write_text
from paci_cli.report.figures import RunData


def index_html(runs: list[RunData], images: list[Path], replays: list[Path], out: Path) -> Path:
    """Write ``out`` (links are relative to its folder)."""
    parts = [
        "<!doctype html><html><head><meta charset='utf-8'><title>paci report</title>",
        "<style>body{font-family:sans-serif;margin:2em;max-width:1100px}"
        "table{border-collapse:collapse;font-size:13px;margin-bottom:2em}"
        "td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}"
        "td:first-child,th:first-child{text-align:left}img{max-width:100%;margin:1em 0}</style>",
        "</head><body><h1>paci report</h1>",
    ]
    for image in images:
        parts.append(f"<img src='{html.escape(image.name)}' alt='{html.escape(image.stem)}'>")
    if replays:
        parts.append("<h2>3D replays</h2><ul>")
        parts += [
            f"<li><a href='{html.escape(r.name)}'>{html.escape(r.stem)}</a></li>" for r in replays
        ]
        parts.append("</ul>")
    for run in runs:
        s = run.summary
        parts.append(
            f"<h2>{html.escape(run.name)}: {html.escape(str(s['status']))}, "
            f"{s['total_time']:.2f} s (nominal {s['nominal_time']:.2f} s)</h2>"
        )
        parts.append(
            "<table><tr><th>segment</th><th>behavior</th><th>start</th><th>duration</th>"
            "<th>nominal</th><th>stops</th><th>switches</th><th>min separation</th></tr>"
        )
        for seg in s["segments"]:
            switches = "; ".join(f"{w['from']}→{w['to']} @{w['time']:.2f}" for w in seg["switches"])
            sep = "-" if seg["min_separation"] is None else f"{seg['min_separation']:.3f}"
            parts.append(
                f"<tr><td>{html.escape(seg['id'])}</td><td>{html.escape(seg['behavior'])}</td>"
                f"<td>{seg['start']:.2f}</td><td>{seg['duration']:.2f}</td>"
                f"<td>{seg['nominal_duration']:.2f}</td><td>{seg['stops']}</td>"
                f"<td>{html.escape(switches)}</td><td>{sep}</td></tr>"
            )
        parts.append("</table>")
    parts.append("</body></html>")
    atomic_write_text(out, "\n".join(parts) + "\n")
    return out
