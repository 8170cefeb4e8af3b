"""paci edit keeps the user's file: only the lines of what changed differ (ruamel round trip)."""

from __future__ import annotations

import difflib
import shutil
from pathlib import Path

import yaml
from typer.testing import CliRunner

from paci_cli.authoring.roundtrip import edited_text
from paci_cli.cli.app import app
from tests.conftest import EXAMPLES, write

runner = CliRunner()


def edit(tmp_path: Path, name: str, answers: list[str]) -> tuple[str, str]:
    """Edit a copy of an example with ``answers``; (text before, text after)."""
    for example in ("customization_a.yaml", "customization_b.yaml"):
        shutil.copy(EXAMPLES / example, tmp_path / example)
    before = (tmp_path / name).read_text()
    path = write(tmp_path, "answers.yaml", yaml.safe_dump(answers))
    result = runner.invoke(app, ["edit", str(tmp_path / name), "--answers", str(path)])
    assert result.exit_code == 0, result.output
    return before, (tmp_path / name).read_text()


def changed(before: str, after: str) -> list[str]:
    return [
        line
        for line in difflib.unified_diff(before.splitlines(), after.splitlines(), lineterm="", n=0)
        if line[:1] in "+-" and not line.startswith(("+++", "---"))
    ]


def test_saving_without_changes_keeps_every_byte(tmp_path: Path) -> None:
    before, after = edit(tmp_path, "customization_a.yaml", ["save"])
    assert after == before
    assert after.startswith("# yaml-language-server: $schema=../schemas/task.schema.json\n")


def test_changing_a_behaviour_changes_its_line_only(tmp_path: Path) -> None:
    answers = ["modify", "grip-A", "", "", "", "", "", "unlimited_time_stop", "", "save"]
    before, after = edit(tmp_path, "customization_a.yaml", answers)
    assert changed(before, after) == [
        "-    behavior: robot_trajectory_restrictive",
        "+    behavior: unlimited_time_stop",
    ]
    assert [line for line in after.splitlines() if line.lstrip().startswith("#")] == [
        line for line in before.splitlines() if line.lstrip().startswith("#")
    ]


def test_moving_a_location_in_a_derived_task_keeps_its_comment(tmp_path: Path) -> None:
    answers = ["location", "C", "0.38 0.15 0.07", "0 180 21.5", "save"]
    before, after = edit(tmp_path, "customization_b.yaml", answers)
    assert changed(before, after) == [
        "-    C: {xyz: [0.38, 0.15, 0.06], rpy: [0, 180, 21.5]}     # the second component, moved",
        "+    C: {xyz: [0.38, 0.15, 0.07], rpy: [0, 180, 21.5]}     # the second component, moved",
    ]


def test_a_new_segment_looks_like_its_siblings() -> None:
    text = (EXAMPLES / "customization_a.yaml").read_text()
    old = yaml.safe_load(text)
    new = yaml.safe_load(text)
    new["segments"].append(
        {
            "id": "wave",
            "plan": {"technique": "tool_operation", "action": "open", "width": 0.05},
            "behavior": "robot_trajectory_restrictive",
        }
    )
    assert changed(text, edited_text(text, old, new)) == [
        "+  - id: wave",
        "+    plan: {technique: tool_operation, action: open, width: 0.05}",
        "+    behavior: robot_trajectory_restrictive",
    ]


def test_unchanged_numbers_keep_their_spelling() -> None:
    text = "version: 1\nname: t\ndefaults: {reaction_distance: 0.150, planning_time: 1.0e+0}\n"
    old = yaml.safe_load(text)
    new = {**old, "defaults": {**old["defaults"], "planning_time": 2.0}}
    assert edited_text(text, old, new) == (
        "version: 1\nname: t\ndefaults: {reaction_distance: 0.150, planning_time: 2.0}\n"
    )


def test_a_new_word_that_yaml_1_1_reads_as_a_bool_is_quoted() -> None:
    text = "version: 1\nname: t\ndescription: a cell\n"
    old = yaml.safe_load(text)
    after = edited_text(text, old, {**old, "description": "yes"})
    assert after == "version: 1\nname: t\ndescription: 'yes'\n"
    assert yaml.safe_load(after)["description"] == "yes"


def test_modifying_a_segment_keeps_the_behaviour_fields_it_does_not_ask(tmp_path: Path) -> None:
    text = (tmp_path / "x").parent.joinpath("task.yaml")
    golden = (Path(__file__).with_name("golden_new.yaml")).read_text()
    text.write_text(
        golden.replace(
            "    behavior: limited_time_stop",
            "    behavior: {kind: limited_time_stop, reaction_distance: 0.2}  # closer",
        )
    )
    before = text.read_text()
    answers = ["modify", "approach", *[""] * 14, "save"]
    path = write(tmp_path, "answers.yaml", yaml.safe_dump(answers))
    result = runner.invoke(app, ["edit", str(text), "--answers", str(path)])
    assert result.exit_code == 0, result.output
    assert text.read_text() == before


def test_a_windows_file_keeps_its_line_ends() -> None:
    text = "# cell\r\nversion: 1\r\nname: t\r\ndescription: a cell\r\n"
    old = yaml.safe_load(text)
    after = edited_text(text, old, {**old, "description": "two cells"})
    assert after == "# cell\r\nversion: 1\r\nname: t\r\ndescription: two cells\r\n"
