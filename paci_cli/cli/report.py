"""``paci report RUN_DIR... -o DIR``: plots, 3D replays and an index page of runs."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from paci_cli.cli.boundary import boundary


@boundary
def report(
    out: Annotated[Path, typer.Option("--out", "-o", help="Folder to write the report into.")],
    runs: Annotated[
        list[Path] | None,
        typer.Argument(help="Run directories.", show_default=False, metavar="RUN_DIR"),
    ] = None,
    segment: Annotated[
        str | None, typer.Option(help="Segment for the cost plot (default: the busiest).")
    ] = None,
    plan: Annotated[
        Path | None, typer.Option(help="The runs' plan: adds a 3D replay of each run.")
    ] = None,
    study: Annotated[
        list[str] | None,
        typer.Option(help="A tuning study's storage (paci tune --study): adds its page."),
    ] = None,
    study_name: Annotated[str, typer.Option(help="The studies' name in the storage.")] = "tune",
) -> None:
    """Plot runs (cumulative time, controller costs, separation) and replay them in 3D.

    The cumulative time is the paper's Fig. 8, the controller costs its Fig. 9. Writes PNG
    plots, with --plan one self-contained 3D replay (HTML) per run, and an index.html page
    showing them all with each run's summary. With --study, a page per tuning study (its
    Pareto front, optimisation history and parameter importances) linked from the index.
    """
    from paci_cli.api import make_report

    if not runs and not study:
        from paci_cli.errors import Diagnostic, UserError

        message = "give run directories, --study, or both"
        raise UserError(message, [Diagnostic("RUN_DIR", 0, 0, "run-dir", message)])
    pages = []
    if study:
        from paci_cli.api import tune_report

        out.mkdir(parents=True, exist_ok=True)
        pages = [tune_report(s, study_name, out) for s in study]
    for path in [*pages, *make_report(runs or [], out, segment, plan, pages)]:
        print(path)
