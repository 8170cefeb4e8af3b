"""``paci schema -o DIR``: write the JSON Schemas of paci's file formats."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from paci_cli.cli.boundary import boundary


@boundary
def schema(
    out: Annotated[Path, typer.Option("--out", "-o", help="Folder to write into.")] = Path(
        "schemas"
    ),
) -> None:
    """Write DIR/task.schema.json (the JSON Schema of the task file)."""
    from paci_cli.api import write_schemas

    for path in write_schemas(out):
        print(path)
