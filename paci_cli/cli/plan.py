"""``paci plan show PLAN``: inspect a compiled plan."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from paci_cli.cli.boundary import boundary

app = typer.Typer(help="Inspect compiled plans.", no_args_is_help=True)


@app.command()
@boundary
def show(
    plan: Annotated[Path, typer.Argument(help="A plan file.", show_default=False)],
) -> None:
    """Check a plan file and print its segment table."""
    from paci_cli.api import read_plan
    from paci_cli.cli.render import print_plan_table

    loaded = read_plan(plan, str(plan))
    print_plan_table(loaded)
    duration = sum(s.nominal_duration for s in loaded.segments)
    print(
        f"{plan}: task {loaded.task.name} ({loaded.task.path}), robot {loaded.robot.name}, "
        f"seed {loaded.seed}, nominal duration {duration:.2f} s (waits excluded)"
    )
