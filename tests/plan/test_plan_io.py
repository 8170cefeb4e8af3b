"""Plan files: written atomically, read back equal, refused when tampered or foreign."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from paci_cli.api import compile_task
from paci_cli.cli.app import app
from paci_cli.errors import PlanFileError
from paci_cli.plan.io import check_robot, read_plan
from tests.conftest import CORPUS, EXAMPLES

runner = CliRunner()
TASK = CORPUS / "valid" / "minimal.yaml"


@pytest.fixture(scope="module")
def plan_file(tmp_path_factory):
    out = tmp_path_factory.mktemp("plan") / "plan.json"
    compile_task(TASK, out)
    return out


def _rewrite(src, dst, change):
    data = json.loads(src.read_text())
    change(data)
    dst.write_text(json.dumps(data))
    return dst


def test_written_plan_reads_back_with_its_provenance(plan_file):
    plan = read_plan(plan_file)
    assert plan.format == "paci-plan" and plan.version == 1
    assert plan.task.name == "minimal" and len(plan.task.sha256) == 64
    assert plan.robot.joint_names == [f"joint_{i}" for i in range(1, 7)]
    assert plan.segments[0].behavior.costs["stop_and_go"].delay == 1.0
    assert plan.segments[0].source.line == 5


def test_a_modified_plan_is_refused(plan_file, tmp_path):
    def nudge(data):
        data["segments"][0]["trajectory"]["q"][3][0] += 0.01

    bad = _rewrite(plan_file, tmp_path / "bad.json", nudge)
    with pytest.raises(PlanFileError) as err:
        read_plan(bad)
    assert "modified after compiling" in err.value.diagnostics[0].message


@pytest.mark.parametrize(
    ("change", "text"),
    [
        (lambda d: d.update(version=99), "plan format version 99 is not supported"),
        (lambda d: d.update(format="other"), "not a paci plan"),
        (lambda d: d["segments"][0].pop("trajectory"), "invalid plan: segments.0.trajectory"),
    ],
)
def test_foreign_or_broken_plans_are_refused(plan_file, tmp_path, change, text):
    bad = _rewrite(plan_file, tmp_path / "bad.json", change)
    with pytest.raises(PlanFileError) as err:
        read_plan(bad)
    assert text in err.value.diagnostics[0].message


def test_not_json_and_missing_files_are_refused(tmp_path):
    (tmp_path / "x.json").write_text("{not json")
    with pytest.raises(PlanFileError):
        read_plan(tmp_path / "x.json")
    with pytest.raises(PlanFileError) as err:
        read_plan(tmp_path / "missing.json")
    assert err.value.diagnostics[0].code == "file-not-found"


def test_a_plan_for_another_robot_is_refused(plan_file):
    plan = read_plan(plan_file)
    check_robot(plan, plan.robot.name, plan.robot.sha256, "plan.json")
    with pytest.raises(PlanFileError) as err:
        check_robot(plan, "edo", "0" * 64, "plan.json")
    assert "recompile" in (err.value.diagnostics[0].hint or "")


def test_compile_command_writes_a_readable_plan(tmp_path):
    out = tmp_path / "a.json"
    result = runner.invoke(app, ["compile", str(EXAMPLES / "customization_b.yaml"), "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert "transfer-A-C" in result.stdout
    assert len(read_plan(out).segments) == 19
    result = runner.invoke(app, ["plan", "show", str(out)])
    assert result.exit_code == 0 and "customization-b" in result.stdout


def test_a_failing_compile_writes_nothing(tmp_path):
    out = tmp_path / "never.json"
    bad = CORPUS / "invalid" / "unknown_planner.yaml"
    result = runner.invoke(app, ["compile", str(bad), "-o", str(out)])
    assert result.exit_code == 1
    assert "error[unknown-planner]" in result.output
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []
