"""paci new / edit / segments: guided authoring through real prompts and answers files."""

from __future__ import annotations

import json
import os
import shutil
import sys
from pathlib import Path

import pexpect
import pytest
import yaml
from typer.testing import CliRunner

from paci_cli.cli.app import app
from paci_cli.cli.boundary import EXIT_INTERRUPTED
from paci_cli.errors import UserError
from tests.conftest import EXAMPLES, write

HERE = Path(__file__).resolve().parent
GOLDEN = HERE / "golden_new.yaml"
runner = CliRunner()

# The questions of a `paci new` session and the answers typed at each (golden_new.yaml).
SESSION = [
    ("task name", "pick-and-place"),
    ("angles in", "deg"),
    ("robot", "edo"),
    ("take the scene", ""),
    ("location name", "P"),
    ("P: position", "0.3 -0.2 0.05"),
    ("P: orientation", "0 180 0"),
    ("location name", ""),
    ("segment id", "approach"),
    ("approach: description", "Above the part, tool down."),
    ("approach: technique", "user_defined"),
    ("approach: goal: as", "location"),
    ("approach: goal: location", "P"),
    ("approach: goal: offset", "0 0 0.1"),
    ("approach: planner", "RRTConnect"),
    ("approach: velocity scale", "1"),
    ("approach: acceleration scale", "0.8"),
    ("approach: behaviour", "limited_time_stop"),
    ("approach: cost overrides", ""),
    ("segment id", "grip"),
    ("grip: description", ""),
    ("grip: technique", "tool_operation"),
    ("grip: action", "close"),
    ("grip: width", "28"),
    ("grip: behaviour", "robot_trajectory_restrictive"),
    ("grip: cost overrides", ""),
    ("segment id", ""),
]


def spawn(args: str, cwd: Path) -> pexpect.spawn:
    """``paci ARGS`` in a real pseudo-terminal (that does not answer cursor-position requests)."""
    env = {**os.environ, "PROMPT_TOOLKIT_NO_CPR": "1"}
    return pexpect.spawn(
        sys.executable,
        ["-m", "paci_cli", *args.split()],
        cwd=str(cwd),
        env=env,
        encoding="utf-8",
        timeout=120,
        dimensions=(40, 200),
    )


def type_answer(child: pexpect.spawn, prompt: str, text: str) -> None:
    """Wait for ``prompt``, clear the pre-filled default (Ctrl-U) and type ``text``."""
    child.expect_exact(prompt)
    child.send("\x15" + text + "\r")


@pytest.mark.slow
def test_new_session_in_a_terminal_writes_the_golden_file(tmp_path: Path) -> None:
    child = spawn("new task.yaml", tmp_path)
    for prompt, text in SESSION:
        type_answer(child, prompt, text)
    child.expect(pexpect.EOF)
    child.close()
    assert child.exitstatus == 0
    assert (tmp_path / "task.yaml").read_text() == GOLDEN.read_text()
    assert runner.invoke(app, ["validate", str(tmp_path / "task.yaml")]).exit_code == 0


def test_answers_file_takes_the_same_path_as_the_prompts(tmp_path: Path) -> None:
    answers = write(tmp_path, "answers.yaml", yaml.safe_dump([text for _, text in SESSION]))
    result = runner.invoke(app, ["new", str(tmp_path / "task.yaml"), "--answers", str(answers)])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "task.yaml").read_text() == GOLDEN.read_text()


@pytest.mark.slow
def test_ctrl_c_mid_session_leaves_no_file(tmp_path: Path) -> None:
    child = spawn("new task.yaml", tmp_path)
    stop = [prompt for prompt, _ in SESSION].index("approach: goal: offset")
    for prompt, text in SESSION[:stop]:
        type_answer(child, prompt, text)
    child.expect_exact("approach: goal: offset")
    child.sendcontrol("c")
    child.expect(pexpect.EOF)
    child.close()
    assert child.exitstatus == EXIT_INTERRUPTED
    assert list(tmp_path.iterdir()) == []


def test_unusable_location_is_asked_again(tmp_path: Path) -> None:
    answers = [text for _, text in SESSION]
    answers[4:4] = ["far", "2 0 0.05", "0 180 0"]  # out of reach: refused, then the question again
    path = write(tmp_path, "answers.yaml", yaml.safe_dump(answers))
    result = runner.invoke(app, ["new", str(tmp_path / "task.yaml"), "--answers", str(path)])
    assert result.exit_code == 0, result.output
    assert "far is not usable" in result.output
    written = yaml.safe_load((tmp_path / "task.yaml").read_text())
    assert list(written["scene"]["locations"]) == ["P"]


def test_a_wrong_answer_is_located_in_the_answers_file(tmp_path: Path) -> None:
    answers = [text for _, text in SESSION]
    answers[10] = "teleport"  # the technique of the first segment
    path = write(tmp_path, "answers.yaml", yaml.safe_dump(answers))
    result = runner.invoke(app, ["new", str(tmp_path / "task.yaml"), "--answers", str(path)])
    assert result.exit_code == 1
    assert (
        f"{path}:11:3: error[value]: answer 11 (approach: technique): 'teleport'" in result.output
    )
    assert not (tmp_path / "task.yaml").exists()


def resolved(path: Path) -> dict[str, object]:
    """The resolved task of a file, without ``extends``."""
    from paci_cli.spec.load import load_task

    data = load_task(path, str(path)).task.model_dump(mode="json")
    data.pop("extends", None)
    return data


def test_edit_as_derives_customization_b_from_a(tmp_path: Path) -> None:
    shutil.copy(EXAMPLES / "customization_a.yaml", tmp_path / "customization_a.yaml")
    derived = tmp_path / "derived_b.yaml"
    result = runner.invoke(
        app,
        [
            "edit",
            str(tmp_path / "customization_a.yaml"),
            "--as",
            str(derived),
            "--answers",
            str(HERE / "answers_b.yaml"),
        ],
    )
    assert result.exit_code == 0, result.output
    written = yaml.safe_load(derived.read_text())
    assert written["extends"] == "customization_a.yaml"
    assert [s["id"] for s in written["segments"]] == ["approach-A", "descend-A", "lift-A"]
    assert resolved(derived) == resolved(EXAMPLES / "customization_b.yaml")


def test_edit_in_place_moves_and_deletes_segments(tmp_path: Path) -> None:
    task = tmp_path / "task.yaml"
    task.write_text(GOLDEN.read_text())
    answers = write(
        tmp_path,
        "answers.yaml",
        yaml.safe_dump(["move", "grip", "1", "delete", "approach", "save"]),
    )
    result = runner.invoke(app, ["edit", str(task), "--answers", str(answers)])
    assert result.exit_code == 0, result.output
    assert [s["id"] for s in yaml.safe_load(task.read_text())["segments"]] == ["grip"]


def test_editing_a_derived_task_in_place_keeps_its_differences(tmp_path: Path) -> None:
    for name in ("customization_a.yaml", "customization_b.yaml"):
        shutil.copy(EXAMPLES / name, tmp_path / name)
    task = tmp_path / "customization_b.yaml"
    answers = write(tmp_path, "answers.yaml", yaml.safe_dump(["save"]))
    result = runner.invoke(app, ["edit", str(task), "--answers", str(answers)])
    assert result.exit_code == 0, result.output
    assert yaml.safe_load(task.read_text())["extends"] == "customization_a.yaml"
    assert resolved(task) == resolved(EXAMPLES / "customization_b.yaml")


def test_quit_saves_nothing(tmp_path: Path) -> None:
    task = tmp_path / "task.yaml"
    task.write_text(GOLDEN.read_text())
    answers = write(tmp_path, "answers.yaml", yaml.safe_dump(["delete", "approach", "quit"]))
    result = runner.invoke(app, ["edit", str(task), "--answers", str(answers)])
    assert result.exit_code == 0, result.output
    assert task.read_text() == GOLDEN.read_text()


def test_a_derived_task_cannot_reorder_the_original() -> None:
    from paci_cli.authoring.wizard import derived

    original = yaml.safe_load(GOLDEN.read_text())
    edited = {**original, "segments": list(reversed(original["segments"]))}
    with pytest.raises(UserError, match="cannot derive"):
        derived(original, edited, "task.yaml")


def test_segments_prints_the_resolved_table_as_json() -> None:
    result = runner.invoke(app, ["segments", str(EXAMPLES / "customization_b.yaml"), "--json"])
    assert result.exit_code == 0, result.output
    rows = json.loads(result.output)
    assert rows[0]["id"] == "approach-A"
    assert rows[0]["plan"]["goal"]["location"] == "D"
    assert rows[1]["behavior"]["kind"] == "robot_trajectory_restrictive"  # inherited from A
