"""``paci validate TASK...``: check task files, report every problem located."""

from __future__ import annotations

import sys
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from paci_cli.cli.boundary import EXIT_OK, EXIT_USER, boundary


class Format(StrEnum):
    """Output formats of ``paci validate``."""

    text = "text"
    json = "json"
    github = "github"


@boundary
def validate(
    files: Annotated[
        list[Path],
        typer.Argument(help="Task files to check.", show_default=False, metavar="TASK"),
    ],
    output_format: Annotated[
        Format, typer.Option("--format", "-f", help="text, json, or github (CI annotations).")
    ] = Format.text,
    kinematics: Annotated[
        bool,
        typer.Option(
            "--kinematics/--no-kinematics",
            help="Check joint limits, reachability (IK) and collisions of every target.",
        ),
    ] = True,
    table: Annotated[
        bool, typer.Option("--table", help="Print the segment table of each valid file.")
    ] = False,
    only_tasks: Annotated[
        bool,
        typer.Option(
            "--only-tasks",
            help="Skip YAML files that are not task files (no top-level segments or extends).",
        ),
    ] = False,
) -> None:
    """Check task files and report every problem with its file, line and column."""
    from paci_cli.api import validate_task_file
    from paci_cli.errors import render_json

    if only_tasks:
        from paci_cli.spec.detect import looks_like_task

        files = [f for f in files if looks_like_task(f)]

    reports = [validate_task_file(f, str(f), kinematics=kinematics) for f in files]
    diagnostics = [d for r in reports for d in r.diagnostics]
    if output_format is Format.json:
        print(render_json(diagnostics))
    elif output_format is Format.github:
        for d in diagnostics:
            print(d.format_github())
    else:
        from paci_cli.cli.render import print_segment_table

        for report in reports:
            for d in report.diagnostics:
                print(d.format_text())
            if report.ok and report.loaded is not None:
                count = len(report.loaded.task.segments)
                print(f"{report.file}: ok ({count} segment{'s' if count != 1 else ''})")
                if table:
                    print_segment_table(report.loaded)
        errors = sum(1 for d in diagnostics if d.severity == "error")
        if errors:
            bad = sum(1 for r in reports if not r.ok)
            print(f"{errors} error(s) in {bad} of {len(reports)} file(s)", file=sys.stderr)
    raise typer.Exit(EXIT_OK if all(r.ok for r in reports) else EXIT_USER)
