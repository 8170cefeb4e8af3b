"""``paci kinds``: every registered technique, behaviour, controller and robot."""

from __future__ import annotations

from typing import Annotated

import typer

from paci_cli.cli.boundary import boundary


@boundary
def kinds(
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")] = False,
) -> None:
    """List every registered technique, behaviour, controller and robot model."""
    from paci_cli.api import list_kinds

    infos = list_kinds()
    if as_json:
        import json

        print(json.dumps([info.__dict__ for info in infos], indent=2))
        return
    from rich.console import Console
    from rich.table import Table
    from rich.text import Text

    table = Table("family", "kind", "description")
    table.columns[1].no_wrap = True  # a kind name is what users copy: never cut it
    for info in infos:  # Text, not markup: "[m]" in a description is a unit, not a style
        table.add_row(info.family, info.kind, Text(info.doc))
    Console(markup=False).print(table)
