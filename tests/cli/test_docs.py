"""docs/cli.md and the README stay true to the commands paci has."""

from __future__ import annotations

import typer

from paci_cli.cli.app import app
from tests.conftest import ROOT


def command_names() -> list[str]:
    """Every command, with its group (``plan show``, ``hov build``)."""
    group = typer.main.get_group(app)
    names = []
    for name, command in group.commands.items():
        sub = getattr(command, "commands", None)
        names += [f"{name} {s}" for s in sub] if sub else [name]
    return names


def test_every_command_is_documented_in_the_cli_reference() -> None:
    reference = (ROOT / "docs" / "cli.md").read_text()
    missing = [n for n in command_names() if f"`paci {n}" not in reference]
    assert not missing, f"commands without a section in docs/cli.md: {missing}"


def test_every_top_level_command_is_in_the_readme() -> None:
    readme = (ROOT / "README.md").read_text()
    top = {n.split()[0] for n in command_names()}
    missing = sorted(n for n in top if f"`paci {n}" not in readme)
    assert not missing, f"commands missing from the README table: {missing}"
