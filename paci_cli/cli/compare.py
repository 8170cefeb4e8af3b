"""``paci compare RUN_DIR...``: cumulative time per segment side by side (paper Fig. 8)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from paci_cli.cli.boundary import boundary


@boundary
def compare(
    runs: Annotated[list[Path], typer.Argument(help="Run directories.", show_default=False)],
) -> None:
    """Print each run's cumulative end time per segment, and the decisions where it stopped."""
    from paci_cli.api import read_run_summary
    from paci_cli.cli.render_run import print_comparison

    print_comparison([(str(run), read_run_summary(run)) for run in runs])
