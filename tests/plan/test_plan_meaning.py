"""A sealed plan is not trusted whole: its meaning is checked when read (issue 16)."""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from paci_cli.api import compile_task, read_plan, robot_for_plan
from paci_cli.cli.app import app
from paci_cli.errors import PlanFileError
from paci_cli.plan.io import check_fresh, content_hash
from paci_cli.robots import ROBOTS_DIR

SEEDS = Path(__file__).resolve().parent.parent / "fuzz" / "seeds"
runner = CliRunner()


@pytest.fixture(scope="module")
def plan_data(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    out = tmp_path_factory.mktemp("plan") / "plan.json"
    compile_task(SEEDS / "small_task.yaml", out)
    return json.loads(out.read_text(encoding="utf-8"))


def _resealed(data: dict[str, Any], change: Callable[[dict[str, Any]], None], path: Path) -> Path:
    """The plan changed and re-sealed (its sha256 recomputed), as a hostile user would."""
    copy = json.loads(json.dumps(data))
    change(copy)
    copy["content_sha256"] = content_hash(copy)
    path.write_text(json.dumps(copy), encoding="utf-8")
    return path


def _behavior(index: int, **values: Any) -> Callable[[dict[str, Any]], None]:
    return lambda d: d["segments"][index]["behavior"].update(values)


def _set_q(d: dict[str, Any], value: float) -> None:
    for row in d["segments"][0]["trajectory"]["q"][-5:]:
        row[1] = value


CHANGES: list[tuple[str, Callable[[dict[str, Any]], None], str]] = [
    ("emergency off", _behavior(0, emergency_distance=-1.0), "emergency_distance"),
    ("t <= R", _behavior(0, inflation_radius=0.2), "d = t - R must be > 0"),
    ("empty controllers", _behavior(0, controllers=[]), "controllers: is empty"),
    ("unknown controller", _behavior(0, controllers=["teleport"]), "unknown controller"),
    ("step 0", lambda d: d["segments"][0]["trajectory"].update(step=0.0), "step: 0 s"),
    ("no segments", lambda d: d.update(segments=[]), "segments: is empty"),
    ("q beyond limits", lambda d: _set_q(d, 2.5), "is outside its limits"),
    (
        "q jumps",
        lambda d: d["segments"][0]["trajectory"]["q"][10].__setitem__(0, 0.3),
        "jumps from the previous sample",
    ),
    (
        "lengths differ",
        lambda d: d["segments"][0]["trajectory"]["qd"].pop(),
        "has 226 samples",
    ),
    (
        "5 m gripper",
        lambda d: d["segments"][1]["tool"].update(width_after=5.0),
        "outside the gripper's range",
    ),
    (
        "home off the path",
        lambda d: d["robot"].update(home=[0.1, 0, 0, 0, 0, 0]),
        "does not start where the previous segment (or home) ends",
    ),
]


@pytest.mark.parametrize(("name", "change", "text"), CHANGES, ids=[c[0] for c in CHANGES])
def test_a_resealed_plan_that_breaks_limits_or_safety_is_refused(
    plan_data: dict[str, Any], tmp_path: Path, name: str, change: Any, text: str
) -> None:
    path = _resealed(plan_data, change, tmp_path / "plan.json")
    with pytest.raises(PlanFileError) as err:
        read_plan(path)
    diagnostic = err.value.diagnostics[0]
    assert diagnostic.code == "plan-invalid" and diagnostic.file == str(path)
    assert text in diagnostic.message


def test_widened_limits_in_the_plan_are_checked_against_the_robot_model(
    plan_data: dict[str, Any], tmp_path: Path
) -> None:
    def widen(d: dict[str, Any]) -> None:
        d["robot"]["limits"]["upper"][1] = 2.6

    path = _resealed(plan_data, widen, tmp_path / "plan.json")
    plan = read_plan(path)  # consistent in itself
    with pytest.raises(PlanFileError) as err:
        robot_for_plan(plan, str(path))
    assert "robot.limits.upper differs from the robot model 'edo'" in str(err.value)
    result = runner.invoke(app, ["plan", "show", str(path)])
    trace = SEEDS / "trace.csv"
    ran = runner.invoke(
        app, ["run", str(path), "--human", str(trace), "--out", str(tmp_path / "r")]
    )
    assert ran.exit_code == 1 and "differs from the robot model" in ran.output
    assert not (tmp_path / "r").exists()
    assert result.exit_code in (0, 1)


def test_plans_name_builtin_robots_not_the_installation(
    plan_data: dict[str, Any], tmp_path: Path
) -> None:
    text = json.dumps(plan_data)
    assert str(ROBOTS_DIR) not in text and str(ROBOTS_DIR.resolve()) not in text
    assert plan_data["robot"]["description"]["base_dir"] == "paci:robots/edo"
    path = tmp_path / "moved.json"
    path.write_text(text, encoding="utf-8")
    plan = read_plan(path)
    assert robot_for_plan(plan, str(path)).name == "edo"


def test_a_stale_plan_is_refused_unless_allowed(tmp_path: Path) -> None:
    task = tmp_path / "task.yaml"
    shutil.copy(SEEDS / "small_task.yaml", task)
    plan_path = tmp_path / "plan.json"
    compile_task(task, plan_path)
    check_fresh(read_plan(plan_path), str(plan_path))  # fresh: nothing to say
    task.write_text(task.read_text(encoding="utf-8") + "\n# edited\n", encoding="utf-8")
    with pytest.raises(PlanFileError) as err:
        check_fresh(read_plan(plan_path), str(plan_path))
    assert err.value.diagnostics[0].code == "stale-plan"
    assert "--allow-stale" in (err.value.diagnostics[0].hint or "")
    trace = SEEDS / "trace.csv"
    args = ["run", str(plan_path), "--human", str(trace), "--out", str(tmp_path / "r"), "-q"]
    refused = runner.invoke(app, args)
    assert refused.exit_code == 1 and "error[stale-plan]" in refused.output
    allowed = runner.invoke(app, [*args, "--allow-stale", "--confirm-after", "0.5"])
    assert allowed.exit_code == 0, allowed.output
    task.unlink()  # the task file is gone: nothing to compare with
    assert runner.invoke(app, [*args, "--confirm-after", "0.5"]).exit_code == 0


def test_a_plan_naming_another_installations_robot_folder_still_loads(
    plan_data: dict[str, Any], tmp_path: Path
) -> None:
    def elsewhere(d: dict[str, Any]) -> None:
        d["robot"]["description"]["base_dir"] = "/opt/other-site/lib/paci_cli/robots/edo"

    path = _resealed(plan_data, elsewhere, tmp_path / "old.json")
    plan = read_plan(path)
    assert Path(plan.robot.description["base_dir"]) == ROBOTS_DIR.resolve() / "edo"  # type: ignore[arg-type]
    assert robot_for_plan(plan, str(path)).name == "edo"
