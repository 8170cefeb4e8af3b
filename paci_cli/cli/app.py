"""The ``paci`` command: a typer app whose commands live one per module."""

from __future__ import annotations

import typer

from paci_cli import __version__
from paci_cli.cli import (
    author,
    boundary,
    compare,
    compile,
    hov,
    kinds,
    plan,
    report,
    run,
    schema,
    send_edo,
    sweep,
    trace,
    tune,
    validate,
)
from paci_cli.cli.helpstyle import PaciGroup

app = typer.Typer(
    name="paci",
    help="Reactive behaviour intelligence for collaborative robot cells (PACI).",
    no_args_is_help=True,
    cls=PaciGroup,
    rich_markup_mode=None,
    pretty_exceptions_enable=False,
)


def _version(value: bool) -> None:
    if value:
        print(f"paci {__version__}")
        raise typer.Exit(0)


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Show the version and exit."
    ),
) -> None:
    """Reactive behaviour intelligence for collaborative robot cells (PACI)."""


app.command()(validate.validate)
app.command()(compile.compile)
app.add_typer(trace.app, name="trace")
app.command()(run.run)
app.command()(compare.compare)
app.command()(sweep.sweep)
app.command()(report.report)
app.command(name="send-edo")(send_edo.send_edo)
app.command()(author.new)
app.command()(author.edit)
app.command()(author.segments)
app.add_typer(plan.app, name="plan")
app.add_typer(hov.app, name="hov")
app.command()(schema.schema)
app.command()(kinds.kinds)
app.add_typer(tune.app, name="tune")


def main() -> None:
    """Console-script entry point."""
    boundary.main(app)
