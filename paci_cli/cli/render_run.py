"""Rich rendering of runs: the run table, the comparison of runs, the live view."""

from __future__ import annotations

import math
import time
from typing import TYPE_CHECKING

from rich.console import Console
from rich.table import Table

from paci_cli.run.summary import RunSummary

if TYPE_CHECKING:
    from paci_cli.run.segment import SegmentRun


def _console(console: Console | None) -> Console:
    if console is not None:
        return console
    console = Console(markup=False)  # "[m]" in a header or a name is text, not a style
    return console if console.is_terminal else Console(width=120, markup=False)


def print_run_table(summary: RunSummary, console: Console | None = None) -> None:
    """One row per executed segment: behaviour, duration vs nominal, stops, switches."""
    console = _console(console)
    table = Table(title=f"run: {summary.status}", title_justify="left")
    for column in (
        "id",
        "behavior",
        "start",
        "duration",
        "nominal",
        "stops",
        "switches",
        "min sep",
    ):
        table.add_column(
            column, justify="left" if column in ("id", "behavior", "switches") else "right"
        )
    for s in summary.segments:
        switches = ", ".join(f"{w.from_}→{w.to} @{w.time:.2f}" for w in s.switches)
        sep = "-" if s.min_separation is None else f"{s.min_separation:.3f}"
        table.add_row(
            s.id,
            s.behavior,
            f"{s.start:.2f}",
            f"{s.duration:.2f}",
            f"{s.nominal_duration:.2f}",
            str(s.stops),
            switches,
            sep,
        )
    console.print(table)


def print_comparison(runs: list[tuple[str, RunSummary]], console: Console | None = None) -> None:
    """Cumulative end time per segment for several runs, then each run's stop decisions."""
    console = _console(console)
    table = Table(title="cumulative execution time per segment [s]", title_justify="left")
    table.add_column("#", justify="right")
    table.add_column("segment")
    for name, _ in runs:
        table.add_column(name, justify="right")
    rows: dict[str, list[str]] = {}
    order: list[str] = []
    for k, (_, summary) in enumerate(runs):
        for s in summary.segments:
            if s.id not in rows:
                rows[s.id] = [""] * len(runs)
                order.append(s.id)
            rows[s.id][k] = f"{s.end:.2f}"
    for i, segment in enumerate(order, start=1):
        table.add_row(str(i), segment, *rows[segment])
    table.add_row("", "status", *(summary.status for _, summary in runs))
    console.print(table)
    for name, summary in runs:
        for s in summary.segments:
            if not s.stops and not s.switches:
                continue
            switches = (
                "; ".join(f"{w.from_} → {w.to} at {w.time:.2f} s" for w in s.switches)
                or "no switch"
            )
            console.print(
                f"{name}: {s.id} ({s.behavior}): {s.duration:.2f} s "
                f"(nominal {s.nominal_duration:.2f} s), {s.stops} stop(s), "
                f"stopped {s.stopped_time:.2f} s, {switches}"
            )


class LiveRunView:
    """A terminal view of a running run: segment, controller, separation, costs (10 Hz)."""

    def __init__(self, console: Console) -> None:
        from rich.live import Live

        self.live = Live(console=console, transient=True, refresh_per_second=10)
        self.last = 0.0

    def __enter__(self) -> LiveRunView:
        self.live.__enter__()
        return self

    def __exit__(self, *exc: object) -> None:
        self.live.__exit__(None, None, None)

    def update(self, t: float, segment: SegmentRun, distance: float) -> None:
        """Redraw at most every 0.1 s of wall time (display only)."""
        now = time.perf_counter()
        if now - self.last < 0.1:
            return
        self.last = now
        costs = ", ".join(f"{k} {v:.2f}" for k, v in segment.costs.items())
        sep = "-" if math.isinf(distance) else f"{distance:.3f} m"
        self.live.update(
            f"t {t:7.2f} s  segment {segment.segment.id}  controller {segment.active_name}  "
            f"separation {sep}  costs: {costs}"
        )
