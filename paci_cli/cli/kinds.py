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

    table = Table("family", "kind", "description")
    for info in infos:
        table.add_row(info.family, info.kind, info.doc)
    Console().print(table)
