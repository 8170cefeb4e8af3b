"""paci new: questions from the registries and the question table; every answer checked, located."""

from __future__ import annotations

import importlib
import re
import shutil
import textwrap
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from paci_cli.authoring.questions import AnswersAsker
from paci_cli.authoring.session import new_task
from paci_cli.authoring.table import LOCATION, SEGMENT, TASK, Question, questions_markdown
from paci_cli.cli.app import app
from paci_cli.errors import UserError
from tests.authoring.test_authoring import SESSION
from tests.conftest import ROOT, write

runner = CliRunner()
ANSWERS = [text for _, text in SESSION]
PROMPTS = [prompt for prompt, _ in SESSION]


def answers_with(**changes: str) -> list[str]:
    """The golden session's answers with the answers to some prompts replaced (by prompt)."""
    out = list(ANSWERS)
    for prompt, text in changes.items():
        out[PROMPTS.index(prompt.replace("_", " "))] = text
    return out


def new(tmp_path: Path, answers: list[str]) -> tuple[int, str, Path]:
    path = write(tmp_path, "answers.yaml", yaml.safe_dump(answers))
    result = runner.invoke(app, ["new", str(tmp_path / "task.yaml"), "--answers", str(path)])
    return result.exit_code, result.output, path


@pytest.mark.parametrize(
    ("index", "answer", "message"),
    [
        (PROMPTS.index("approach: cost overrides"), "replan.base=four", "'four' is not a number"),
        (PROMPTS.index("approach: cost overrides"), "teleport.base=1", "no controller 'teleport'"),
        (PROMPTS.index("approach: acceleration scale"), "fast", "a number in (0, 1]"),
        (PROMPTS.index("approach: acceleration scale"), "nan", "a number in (0, 1]"),
        (PROMPTS.index("approach: goal: offset"), "0 0", "give 3 numbers separated by spaces"),
        (PROMPTS.index("P: position"), "1e999 0 0", "give 3 numbers separated by spaces"),
        (PROMPTS.index("location name"), "my place", "is not a name"),
        (PROMPTS.index("grip: width"), "wide", "a number"),
    ],
)
def test_a_bad_answer_is_an_error_at_its_line(
    tmp_path: Path, index: int, answer: str, message: str
) -> None:
    answers = list(ANSWERS)
    answers[index] = answer
    code, output, path = new(tmp_path, answers)
    assert code == 1, output
    assert f"{path}:{index + 1}:3: error[value]: answer {index + 1} (" in output
    assert message in output
    assert not (tmp_path / "task.yaml").exists()


def test_a_waypoint_count_must_be_a_whole_number(tmp_path: Path) -> None:
    answers = [*ANSWERS[:10], "relevant_trajectory", "2.5"]
    code, output, path = new(tmp_path, answers)
    assert code == 1
    assert f"{path}:12:3: error[value]: answer 12 (approach: how many waypoints" in output
    assert "a whole number from 1 to 50" in output


def test_the_documented_example_error_is_what_paci_says(tmp_path: Path) -> None:
    code, output, _ = new(tmp_path, answers_with(**{"approach: goal: offset": "0 0"}))
    assert code == 1
    doc = " ".join((ROOT / "docs" / "task-file.md").read_text().split())
    said = output.splitlines()[0].split("answers.yaml:", 1)[1]
    assert "answers.yaml:" + said in doc


def test_empty_as_the_scene_is_located_in_the_answers_file(tmp_path: Path) -> None:
    code, output, path = new(tmp_path, answers_with(**{"take the scene": "empty"}))
    assert code == 1
    assert (
        f"{path}:4:3: error[value]: answer 4 (take the scene from a task file (empty: an empty "
        "table)): no task file 'empty' (leave the answer empty for an empty table)"
    ) in output
    assert "empty: error" not in output


def test_a_broken_scene_file_is_refused_with_its_own_position(tmp_path: Path) -> None:
    write(tmp_path, "cell.yaml", "version: 1\nname: [x\n")
    code, output, path = new(tmp_path, answers_with(**{"take the scene": "cell.yaml"}))
    assert code == 1
    assert f"{path}:4:3: error[value]: answer 4" in output
    assert "cannot take the scene from 'cell.yaml' (cell.yaml:" in output


def test_an_unusable_location_does_not_name_the_probe(tmp_path: Path) -> None:
    answers = list(ANSWERS)
    answers[4:4] = ["far", "2 0 0.05", "0 180 0"]
    code, output, _ = new(tmp_path, answers)
    assert code == 0, output
    assert "location far is not usable: no joint configuration reaches" in output
    assert "check-location" not in output


def test_a_metre_sized_width_in_mm_gets_the_likely_fix(tmp_path: Path) -> None:
    code, output, _ = new(tmp_path, answers_with(**{"grip: width": "0.03"}))
    assert code == 0, output
    assert (
        "warning: grip: width 0.03 mm is less than a millimetre; if you meant 0.03 m, answer 30 (mm)"
        in output
    )


def test_a_width_in_mm_is_written_in_metres(tmp_path: Path) -> None:
    code, output, _ = new(tmp_path, answers_with(**{"grip: width": "30"}))
    assert code == 0, output
    assert "less than a millimetre" not in output
    written = yaml.safe_load((tmp_path / "task.yaml").read_text())
    assert written["segments"][1]["plan"]["width"] == 0.03


def test_running_out_of_answers_points_at_the_last_one(tmp_path: Path) -> None:
    code, output, path = new(tmp_path, ANSWERS[:5])
    assert code == 1
    assert (
        f"{path}:5:3: error[missing-field]: the answers end after answer 5; no answer left for: P: position"
        in output
    )


def test_an_answer_that_is_a_list_is_located(tmp_path: Path) -> None:
    path = write(tmp_path, "answers.yaml", "- t\n- deg\n- [edo]\n")
    result = runner.invoke(app, ["new", str(tmp_path / "task.yaml"), "--answers", str(path)])
    assert result.exit_code == 1
    assert f"{path}:3:3: error[type]: an answer is one line of text" in result.output


def test_answers_are_taken_as_written(tmp_path: Path) -> None:
    path = write(tmp_path, "answers.yaml", "- yes\n- 0.10\n- ''\n")
    asker = AnswersAsker.from_file(path)
    assert asker.answers == ["yes", "0.10", ""]


def test_new_offers_every_registered_robot_and_a_urdf(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from paci_cli.robots import BUILTIN_ROBOTS

    monkeypatch.setattr(BUILTIN_ROBOTS, "_entries", dict(BUILTIN_ROBOTS._entries))
    BUILTIN_ROBOTS.register("throwaway_arm", "edo", "a robot registered by a test")
    asker = AnswersAsker(["t", "deg", "nosuch"])
    with pytest.raises(UserError) as caught:
        new_task(asker, tmp_path)
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.message.endswith(
        "is not one of " + ", ".join([*BUILTIN_ROBOTS.kinds(), "urdf"])
    )
    assert "throwaway_arm" in diagnostic.message


def joint_session(robot: list[str], joints: str) -> list[str]:
    return [
        "t", "deg", *robot, "", "",  # no locations
        "home", "", "user_defined", "joints", joints, "", "", "", "", "", "",
        "limited_time_stop", "", "",
    ]  # fmt: skip


def test_joints_are_asked_by_the_robots_own_names(tmp_path: Path, edo) -> None:
    asker = AnswersAsker(joint_session(["edo"], "0 10 20 0 30 0"))
    data = new_task(asker, tmp_path)
    names = " ".join(edo.joint_names)
    assert any(f"home: goal: joints {names} [deg] 0 10 20 0 30 0" == line for line in asker.log)
    assert data["segments"][0]["plan"]["goal"] == {"joints": [0.0, 10.0, 20.0, 0.0, 30.0, 0.0]}


def test_a_joint_vector_of_the_wrong_length_is_refused(tmp_path: Path, edo) -> None:
    asker = AnswersAsker(joint_session(["edo"], "0 10 20"))
    with pytest.raises(UserError) as caught:
        new_task(asker, tmp_path)
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.line == 10
    assert f"give {len(edo.joint_names)} joint values, one per joint" in diagnostic.message


def test_a_urdf_robot_gets_its_links_and_joints_asked(tmp_path: Path) -> None:
    shutil.copy(ROOT / "paci_cli" / "robots" / "edo" / "edo.urdf", tmp_path / "arm.urdf")
    session = joint_session(["urdf", "arm.urdf", "tcp", "45", "0 80 40"], "0 10 20 0 30 0")
    asker = AnswersAsker(session)
    data = new_task(asker, tmp_path)
    assert data["robot"] == {
        "model": {
            "urdf": "arm.urdf",
            "tool_frame": "tcp",
            "acceleration_limits": [45.0] * 6,
            "gripper": {"min_width": 0.0, "max_width": 0.08, "speed": 0.04},
        }
    }
    joint_prompt = next(line for line in asker.log if line.startswith("home: goal: joints "))
    assert "joint_1 joint_2 joint_3 joint_4 joint_5 joint_6 [deg]" in joint_prompt


def test_a_urdf_tool_frame_is_one_of_its_links(tmp_path: Path) -> None:
    shutil.copy(ROOT / "paci_cli" / "robots" / "edo" / "edo.urdf", tmp_path / "arm.urdf")
    with pytest.raises(UserError) as caught:
        new_task(AnswersAsker(["t", "deg", "urdf", "arm.urdf", "tpc"]), tmp_path)
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.line == 5
    assert diagnostic.hint == "did you mean 'tcp'?"


def test_a_file_that_is_not_a_urdf_is_refused(tmp_path: Path) -> None:
    write(tmp_path, "arm.urdf", "<launch/>")
    with pytest.raises(UserError, match="bad answer") as caught:
        new_task(AnswersAsker(["t", "deg", "urdf", "arm.urdf"]), tmp_path)
    assert "is not a URDF: its root element is <launch>" in caught.value.diagnostics[0].message


THROWAWAY = '''
    """A technique registered by a test, in a module of its own."""

    from typing import Literal

    from paci_cli.formats.targets import Target
    from paci_cli.techniques.base import TechniqueSpec


    class Spec(TechniqueSpec):
        """Sweep the tool over a target, back and forth."""

        technique: Literal["throwaway_sweep"]
        goal: Target
        passes: int = 1
        """How many times to sweep [-]."""
'''


def test_a_technique_in_a_new_module_is_offered_with_its_own_questions(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from paci_cli.techniques import TECHNIQUES

    write(tmp_path / "plugins", "throwaway_sweep.py", textwrap.dedent(THROWAWAY))
    monkeypatch.syspath_prepend(str(tmp_path / "plugins"))
    spec = importlib.import_module("throwaway_sweep").Spec
    monkeypatch.setattr(TECHNIQUES, "_entries", dict(TECHNIQUES._entries))
    TECHNIQUES.register(spec.kind_name(), spec, spec.__doc__ or "")

    assert "`throwaway_sweep` | `goal`, `passes` [-] (optional)" in questions_markdown()
    answers = ANSWERS[: PROMPTS.index("approach: technique")]
    answers += ["throwaway_sweep", "location", "P", "", "3"]
    asker = AnswersAsker(answers)
    with pytest.raises(UserError):  # the answers end after its last field
        new_task(asker, tmp_path)
    assert "approach: technique throwaway_sweep" in asker.log
    assert "approach: passes [-] (empty: 1) 3" in asker.log


def test_the_session_follows_the_question_table(tmp_path: Path) -> None:
    asker = AnswersAsker(ANSWERS)
    new_task(asker, tmp_path)
    asked = [
        line
        for line in asker.log
        if not line.startswith(("warning", "location ", "approach:", "grip:"))
    ]
    always = [q.prompt for q in TASK if q.prompt and not q.when]
    assert [a for a in asked if any(a.startswith(p) for p in always)][: len(always)] == [
        f"{p} {a}" for p, a in zip(always, ["pick-and-place", "deg", "edo", ""], strict=True)
    ]


def test_the_docs_show_the_question_table() -> None:
    text = (ROOT / "docs" / "task-file.md").read_text(encoding="utf-8")
    assert questions_markdown() in text, "run: python tools/write_authoring_doc.py"


THROWAWAY_BEHAVIOR = '''
    """A behaviour registered by a test, in a module of its own."""

    from typing import ClassVar, Literal

    from paci_cli.behaviors.base import BehaviorSpec, Cost


    class Spec(BehaviorSpec):
        """Wait a fixed time, then go around."""

        kind: Literal["throwaway_patience"]
        patience: float = 2.0
        """How long to wait before going around [s]."""
        controllers: ClassVar[tuple[str, ...]] = ("stop_and_go", "replan")
        default_costs: ClassVar[dict[str, Cost]] = {
            "stop_and_go": Cost(0.0, 0.0, 1.0),
            "replan": Cost(2.0, 0.0, 0.0),
        }
'''


def test_a_behaviour_in_a_new_module_is_offered_with_its_own_questions(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from paci_cli.behaviors import BEHAVIORS

    write(tmp_path / "plugins", "throwaway_patience.py", textwrap.dedent(THROWAWAY_BEHAVIOR))
    monkeypatch.syspath_prepend(str(tmp_path / "plugins"))
    spec = importlib.import_module("throwaway_patience").Spec
    monkeypatch.setattr(BEHAVIORS, "_entries", dict(BEHAVIORS._entries))
    BEHAVIORS.register(spec.kind_name(), spec, spec.__doc__ or "")

    answers = ANSWERS[: PROMPTS.index("approach: behaviour")]
    answers += ["throwaway_patience", "5", "replan.base=3"]
    asker = AnswersAsker(answers)
    with pytest.raises(UserError):  # the answers end after its cost overrides
        new_task(asker, tmp_path)
    assert "approach: behaviour throwaway_patience" in asker.log
    assert "approach: patience [s] (empty: 2) 5" in asker.log
    assert any(
        line.startswith("approach: cost overrides, e.g. replan.base=4") for line in asker.log
    )


def template(prompt: str) -> re.Pattern[str]:
    """A question's prompt template as a pattern over logged lines."""
    parts = re.split(r"\{[a-z]+\}", prompt)
    return re.compile("^" + ".+?".join(re.escape(p) for p in parts))


@pytest.mark.parametrize(
    ("table", "keys", "first"),
    [
        (LOCATION, ["location_name", "position", "orientation", "location_name"], "location name"),
        (SEGMENT, ["segment_id", "description", "technique", "behavior", "costs"], "segment id"),
    ],
)
def test_locations_and_segments_are_asked_in_table_order(
    tmp_path: Path, table: tuple[Question, ...], keys: list[str], first: str
) -> None:
    asker = AnswersAsker(ANSWERS)
    new_task(asker, tmp_path)
    patterns = [(q.key, template(q.prompt)) for q in table if q.key != "fields"]
    start = next(k for k, line in enumerate(asker.log) if line.startswith(first))
    asked = []
    for line in asker.log[start:]:
        key = next((key for key, pattern in patterns if pattern.match(line)), None)
        if key is not None:
            asked.append(key)
    assert asked[: len(keys)] == keys


def test_joint_names_of_a_urdf_robot_use_the_validators_description():
    """A Panda given by path, with its hand as the gripper: the 7 arm joints are asked."""
    from paci_cli.authoring.robot import joint_names
    from paci_cli.robots import ROBOTS_DIR

    panda = ROBOTS_DIR / "panda"
    block = {
        "model": {
            "urdf": str(panda / "panda.urdf"),
            "srdf": str(panda / "panda.srdf"),
            "tool_frame": "panda_hand_tcp",
            "acceleration_limits": [10.0] * 7,
            "gripper": {"max_width": 0.08, "speed": 0.05, "joints": ["panda_finger_joint1"]},
        }
    }
    names = joint_names(block, panda, deg=False)
    assert names == [f"panda_joint{k}" for k in range(1, 8)], names
