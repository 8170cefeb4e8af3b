"""``paci report RUN_DIR... -o DIR``: plots, 3D replays and an index page of runs."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from paci_cli.cli.boundary import boundary


@boundary
def report(
    runs: Annotated[
        list[Path],
        typer.Argument(help="Run directories.", show_default=False, metavar="RUN_DIR"),
    ],
    out: Annotated[Path, typer.Option("--out", "-o", help="Folder to write the report into.")],
    segment: Annotated[
        str | None, typer.Option(help="Segment for the cost plot (default: the busiest).")
    ] = None,
    plan: Annotated[
        Path | None, typer.Option(help="The runs' plan: adds a 3D replay of each run.")
    ] = None,
) -> None:
    """Plot runs (cumulative time, controller costs, separation) and replay them in 3D.

    The cumulative time is the paper's Fig. 8, the controller costs its Fig. 9. Writes PNG
    plots, with --plan one self-contained 3D replay (HTML) per run, and an index.html page
    showing them all with each run's summary.
    """
    from paci_cli.api import make_report

    for path in make_report(runs, out, segment, plan):
        print(path)
