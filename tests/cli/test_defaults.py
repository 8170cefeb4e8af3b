"""Everyday defaults: compile's output beside the task, a run in an empty cell, did-you-mean."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from paci_cli.cli.app import app
from paci_cli.cli.compile import default_plan_path
from paci_cli.errors import UserError
from paci_cli.plan.io import read_plan
from paci_cli.run.overrides import check_overrides
from tests.conftest import CORPUS
from tests.run.helpers import example_plan, example_plan_file

runner = CliRunner()


@pytest.mark.parametrize(
    "task,plan",
    [
        ("cells/a.yaml", "cells/a.plan.json"),
        ("b.yml", "b.plan.json"),
        ("tasks/c.task.yaml", "tasks/c.plan.json"),
        (".task.yaml", ".task.plan.json"),
    ],
)
def test_the_default_plan_goes_beside_the_task(task, plan):
    assert default_plan_path(Path(task)) == Path(plan)


def test_compile_without_out_writes_task_plan_json(tmp_path):
    task = tmp_path / "minimal.yaml"
    shutil.copy(CORPUS / "valid" / "minimal.yaml", task)
    result = runner.invoke(app, ["compile", str(task), "--quiet"])
    assert result.exit_code == 0, result.output
    assert read_plan(tmp_path / "minimal.plan.json").segments[0].id == "reach"


def test_run_without_a_human_runs_an_empty_cell(tmp_path):
    out = tmp_path / "run"
    argv = ["run", str(example_plan_file()), "--out", str(out), "--confirm-after", "1", "-q"]
    result = runner.invoke(app, argv)
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "completed"
    segments = summary["segments"]
    assert all(s["min_separation"] is None and s["stops"] == 0 for s in segments)
    assert all(s["switches"] == [] for s in segments)


@pytest.mark.parametrize(
    "override,hint",
    [
        ({"transfer-A-C": "unlimted_time_stop"}, "did you mean 'unlimited_time_stop'?"),
        ({"trasnfer-A-C": "unlimited_time_stop"}, "did you mean 'transfer-A-C'?"),
        ({"transfer-A-C": "zzz"}, "behaviours: limited_time_stop, unlimited_time_stop"),
    ],
)
def test_a_misspelt_behavior_override_gets_did_you_mean(override, hint):
    plan, _ = example_plan()
    with pytest.raises(UserError) as caught:
        check_overrides(plan, override)
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.hint.startswith(hint)


def test_hov_check_of_a_misspelt_segment_names_the_close_one(tmp_path):
    from paci_cli.api import check_hov, compile_task
    from tests.conftest import EXAMPLES

    plan = tmp_path / "hov.plan.json"
    compile_task(EXAMPLES / "hov" / "task.yaml", plan)
    with pytest.raises(UserError) as caught:
        check_hov(plan, "transfer-a-c", [EXAMPLES / "hov" / "trace05.csv"])
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.hint == "did you mean 'transfer-A-C'?"
