"""Fuzzing ``paci new --answers``: whatever the file holds, paci never crashes and every
rejection points into the answers file (issue 16). Bounded by example count, seeded."""

from __future__ import annotations

import re
import tempfile
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from paci_cli.cli.app import app
from tests.authoring.test_authoring import SESSION

runner = CliRunner()
BASES = [
    [text for _, text in SESSION],
    [
        str(a)
        for a in yaml.safe_load(Path(__file__).with_name("answers_waypoints.yaml").read_text())
    ],
]
"""Valid sessions the mutations start from: the golden one, and one with waypoints."""

# Answers that broke the wizard before (issue 16) and their relatives: words where numbers are
# asked, fractions where counts are, huge, tiny, negative, non-finite, wrong counts, names that
# are not names, files that do not exist, controller and term typos, odd characters.
HOSTILE = [
    "four", "2.5", "-1", "0", "1e999", "-1e999", "nan", "inf", "1e308 1e308 1e308", "1e-320",
    "0 0", "0 0 0 0", "1,2,3", "0 180 0", "replan.base=four", "replan.base", "=4", "a.b=1",
    "stop_and_go.delay=-3", "alert.dist=0.2", "empty", "../nosuch.yaml", "/dev/null", ".",
    "my place", "ünïcödé", "x" * 300, "\t", "default", "previous", "joints", "pose",
    "location", "wait", "open", "close", "urdf", "human_contact", "tool_operation",
    "relevant_trajectory", "human_occupancy_volumes", "50", "51", "100000", "P", "Q",
    "True", "null", "~", "'", '"', "#", "- a", "{a: 1}", "[1, 2]",
]  # fmt: skip

answer = st.one_of(
    st.sampled_from(HOSTILE),
    st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=12),
    st.from_regex(r"-?\d{0,3}(\.\d{0,3})?( -?\d{0,3}(\.\d{0,3})?){0,6}", fullmatch=True),
)


@st.composite
def answers_files(draw: st.DrawFn) -> str:
    """The golden session's answers, mutated; rarely, bytes of the file itself changed."""
    answers = list(draw(st.sampled_from(BASES)))
    for _ in range(draw(st.integers(1, 4))):
        where = draw(st.integers(0, len(answers)))
        how = draw(st.sampled_from(["replace", "insert", "delete", "truncate"]))
        if how == "replace" and where < len(answers):
            answers[where] = draw(answer)
        elif how == "insert":
            answers.insert(where, draw(answer))
        elif how == "delete" and where < len(answers):
            del answers[where]
        elif how == "truncate":
            answers = answers[:where]
    text = yaml.safe_dump(answers, allow_unicode=True)
    if draw(st.integers(0, 9)) == 0:  # byte-level: cut the text or splice in a character
        cut = draw(st.integers(0, len(text)))
        text = (
            text[:cut]
            + draw(st.sampled_from(["", "\x00", "\ufeff", ":", "[", "!!float x", "&a *a"]))
            + text[cut:]
        )
    return text


LOCATED = re.compile(r"^(?P<file>.+?):(?P<line>\d+):(?P<col>\d+): (error|warning)\[[a-z-]+\]: ")


def test_the_base_sessions_are_valid(tmp_path: Path) -> None:
    for k, answers in enumerate(BASES):
        path = tmp_path / f"answers{k}.yaml"
        path.write_text(yaml.safe_dump(answers))
        result = runner.invoke(app, ["new", str(tmp_path / f"t{k}.yaml"), "--answers", str(path)])
        assert result.exit_code == 0, result.output


@pytest.mark.slow
@settings(
    max_examples=60,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(text=answers_files())
def test_no_answers_file_crashes_paci_new_and_every_error_is_located(text: str) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "answers.yaml"
        path.write_text(text, encoding="utf-8")
        result = runner.invoke(
            app, ["new", str(Path(folder) / "task.yaml"), "--answers", str(path)]
        )
        assert result.exit_code in (0, 1), result.output  # never 3 (internal error) or a traceback
        assert "Traceback" not in result.output and "internal error" not in result.output
        errors = [line for line in result.output.splitlines() if "error[" in line]
        if result.exit_code == 1:
            assert errors, result.output
            for line in errors:
                found = LOCATED.match(line)
                assert found is not None, line
                assert found["file"] == str(path) and int(found["line"]) >= 1, line
            assert not (Path(folder) / "task.yaml").exists()
        else:
            assert (Path(folder) / "task.yaml").is_file()


EDIT_WORDS = [
    "list", "add", "modify", "delete", "move", "location", "save", "quit", "approach", "grip",
    "1", "2", "3", "", "P", "0.3 -0.2 0.05", "0 180 0", "user_defined", "tool_operation",
    "close", "wait", "28", "limited_time_stop", "robot_trajectory_restrictive", "joints",
    "previous", "relevant_trajectory", "0 0 0.1",
]  # fmt: skip


@settings(max_examples=25, deadline=None, derandomize=True)
@given(
    answers=st.lists(st.one_of(st.sampled_from(EDIT_WORDS), answer), max_size=30),
    derive=st.booleans(),
)
def test_no_answers_file_crashes_paci_edit(answers: list[str], derive: bool) -> None:
    golden = Path(__file__).with_name("golden_new.yaml").read_text()
    with tempfile.TemporaryDirectory() as folder:
        task = Path(folder) / "task.yaml"
        task.write_text(golden)
        path = Path(folder) / "answers.yaml"
        path.write_text(yaml.safe_dump([*answers, "save"]))
        derived = ["--as", str(Path(folder) / "derived.yaml")] if derive else []
        result = runner.invoke(app, ["edit", str(task), "--answers", str(path), *derived])
        assert result.exit_code in (0, 1), result.output
        for line in result.output.splitlines():
            if "error[" in line and not line.startswith("--as:"):
                found = LOCATED.match(line)
                assert found is not None and found["file"] == str(path), line
        if result.exit_code == 1 and not derive:
            assert task.read_text() == golden  # nothing half-written
