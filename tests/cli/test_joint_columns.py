"""validate --table and plan show print the joint configuration each segment ends in (the IK
solution chosen for a pose target) and, for the e.DO, its IK branch."""

from __future__ import annotations

import io

from rich.console import Console
from typer.testing import CliRunner

from paci_cli.api import read_plan, validate_task_file
from paci_cli.cli.app import app
from paci_cli.cli.render import print_plan_table, print_segment_table
from tests.conftest import write
from tests.run.helpers import example_plan_file

runner = CliRunner()

FLIP = """version: 1
name: flip
units: {angles: deg}
robot: {model: edo}
scene:
  locations:
    P: {xyz: [0.30, -0.20, 0.05], rpy: [180, 0, 0]}
segments:
  - id: to-P
    plan: {technique: user_defined, goal: {location: P}}
    behavior: limited_time_stop
"""


def _wide() -> tuple[Console, io.StringIO]:
    out = io.StringIO()
    return Console(file=out, width=250, markup=False), out


def _table(path) -> str:
    report = validate_task_file(path)
    console, out = _wide()
    print_segment_table(report.loaded, console, report.resolution)
    return out.getvalue()


def test_validate_table_shows_a_flipped_branch_and_the_pinned_one(tmp_path):
    flipped = write(tmp_path, "f.yaml", FLIP)
    result = runner.invoke(app, ["validate", "--table", str(flipped)])
    assert result.exit_code == 0  # a warning, not an error
    assert "warning[ik-branch]" in result.stdout and "end joints [deg]" in result.stdout
    assert "146.3 -51.6 -81.5 0.0 -46.9 -33.7 back/up/flip" in _table(flipped)
    pinned = FLIP.replace("rpy: [180, 0, 0]}", "rpy: [180, 0, 0], branch: {shoulder: front}}")
    path = write(tmp_path, "p.yaml", pinned)
    assert [d for d in validate_task_file(path).diagnostics if d.code != "stopping-distance"] == []
    assert "-33.7 51.6 81.5 0.0 46.9 146.3 front/up/noflip" in _table(path)


def test_plan_show_lists_end_joints_of_motions():
    result = runner.invoke(app, ["plan", "show", str(example_plan_file())])
    assert result.exit_code == 0 and "end joints [deg]" in result.stdout
    console, out = _wide()
    print_plan_table(read_plan(example_plan_file()), console)
    rows = out.getvalue().splitlines()
    assert "(holds) gripper 80 → 28 mm" in next(r for r in rows if " grip-A " in r)
    assert "(holds) gripper 28 → 60 mm" in next(r for r in rows if " release-C " in r)
    assert "0.0 0.0 0.0 0.0 0.0 0.0 front/up/noflip" in next(r for r in rows if " home " in r)
