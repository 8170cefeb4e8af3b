"""Help texts show their units, value types in words, flags bare; completion is installable."""

from __future__ import annotations

import re

import pytest
import typer
from typer.testing import CliRunner

from paci_cli.api import list_kinds
from paci_cli.cli.app import app
from paci_cli.cli.helpstyle import type_word

runner = CliRunner()
BRACKETED = re.compile(r"\[[^\[\]]+\]")


def commands() -> list[tuple[list[str], object]]:
    """(argv prefix, click command) of every command, group commands included."""
    found = []

    def walk(prefix: list[str], command: object) -> None:
        found.append((prefix, command))
        for name, sub in getattr(command, "commands", {}).items():
            walk([*prefix, name], sub)

    walk([], typer.main.get_command(app))
    return found


def squeeze(text: str) -> str:
    return " ".join(text.split())


COMMANDS = commands()


@pytest.mark.parametrize("argv,command", COMMANDS, ids=[" ".join(a) or "paci" for a, _ in COMMANDS])
def test_no_help_text_loses_a_bracketed_unit(argv, command):
    result = runner.invoke(app, [*argv, "--help"], terminal_width=100)
    assert result.exit_code == 0, result.output
    shown = squeeze(result.output)
    texts = [command.help or ""] + [getattr(p, "help", None) or "" for p in command.params]
    units = [u for text in texts for u in BRACKETED.findall(squeeze(text))]
    missing = [u for u in units if u not in shown]
    assert not missing, f"paci {' '.join(argv)} --help lost {missing}"


@pytest.mark.parametrize("argv,command", COMMANDS, ids=[" ".join(a) or "paci" for a, _ in COMMANDS])
def test_help_shows_value_types_in_words_and_flags_bare(argv, command):
    shown = runner.invoke(app, [*argv, "--help"], terminal_width=100).output
    assert not re.search(r"<(bool|list\[|path|str|int|float)", shown), shown
    assert "{" not in shown.splitlines()[0]  # the usage line: TASK, not {task}


def test_the_units_of_a_run_option_are_shown():
    shown = squeeze(runner.invoke(app, ["run", "--help"], terminal_width=100).output)
    assert "Uniform noise ± [m]." in shown
    assert (
        "--sensor-noise NUMBER" in shown and "--quiet " in shown and "--quiet NUMBER" not in shown
    )


def test_every_kinds_line_keeps_its_bracketed_units():
    result = runner.invoke(app, ["kinds"], terminal_width=100)
    assert result.exit_code == 0
    shown = squeeze(result.output.replace("│", " "))
    missing = [u for info in list_kinds() for u in BRACKETED.findall(info.doc) if u not in shown]
    assert not missing, missing
    assert all(info.kind in result.output for info in list_kinds())  # no kind name cut short


def test_shell_completion_can_be_installed():
    shown = runner.invoke(app, ["--help"]).output
    assert "--install-completion" in shown and "--show-completion" in shown


def test_short_help_is_not_cut_at_an_abbreviation():
    shown = runner.invoke(app, ["--help"], terminal_width=100).output
    assert not re.search(r"\b(Fig|al)\.\s*$", shown, re.MULTILINE), shown


@pytest.mark.parametrize(
    "label,word",
    [
        ("<path>", "PATH"),
        ("<float range>", "NUMBER"),
        ("<int>", "INTEGER"),
        ("<str>", "TEXT"),
        ("<bool>", ""),
        ("<list[Path]>", "PATH..."),
        ("<text|json|github>", "text|json|github"),
    ],
)
def test_type_words(label, word):
    assert type_word(label) == word


def test_schema_titles_are_meaningful_and_unique():
    from paci_cli.api import task_schema

    titles = [d.get("title") for d in task_schema()["$defs"].values()]
    assert "Spec" not in titles and len(set(titles)) == len(titles), titles
    assert "behavior: limited_time_stop" in titles and "plan: user_defined" in titles


def test_tables_keep_the_bracketed_units_of_their_headers():
    from tests.conftest import EXAMPLES
    from tests.run.helpers import example_plan_file

    argv = ["validate", "--table", "--no-kinematics", str(EXAMPLES / "customization_a.yaml")]
    segments = runner.invoke(app, argv).output
    assert "t [m]" in segments and "R [m]" in segments
    plan = runner.invoke(app, ["plan", "show", str(example_plan_file())]).output
    assert "planning [ms]" in plan and "duration [s]" in plan


def test_the_version_is_written_once():
    import importlib.metadata
    import tomllib

    from paci_cli import __version__
    from tests.conftest import ROOT

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert "version" not in project["project"] and project["project"]["dynamic"] == ["version"]
    assert project["tool"]["setuptools"]["dynamic"]["version"] == {"attr": "paci_cli.__version__"}
    assert runner.invoke(app, ["--version"]).output == f"paci {__version__}\n"
    assert importlib.metadata.version("paci") == __version__  # make re-installs when it changes
