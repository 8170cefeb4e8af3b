"""``paci compare RUN_DIR...``: cumulative time per segment side by side (paper Fig. 8)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from paci_cli.cli.boundary import boundary


@boundary
def compare(
    runs: Annotated[list[Path], typer.Argument(help="Run directories.", show_default=False)],
) -> None:
    """Print each run's cumulative end time per segment, and the decisions where it stopped."""
    from paci_cli.cli.render import print_comparison
    from paci_cli.errors import Diagnostic, UserError

    summaries = []
    for run in runs:
        path = run / "summary.json"
        try:
            summaries.append((str(run), json.loads(path.read_text(encoding="utf-8"))))
        except (OSError, json.JSONDecodeError) as exc:
            raise UserError(
                f"not a run directory: {run}",
                [Diagnostic(str(path), 0, 0, "file-not-found", f"cannot read {path}: {exc}")],
            ) from None
    print_comparison(summaries)
