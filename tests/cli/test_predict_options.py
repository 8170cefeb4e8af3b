"""``--predict`` / ``--horizon`` on the command line: located errors, and what a run records."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from paci_cli.cli.app import app
from tests.conftest import EXAMPLES
from tests.run.helpers import example_plan_file

runner = CliRunner()


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (
            ["--predict", "kalmn"],
            "--predict: error[run-option]: --predict: unknown predictor 'kalmn'\n"
            "    hint: did you mean 'kalman'? (known: none, constant_velocity, kalman)",
        ),
        (
            ["--predict", "kalman", "--horizon", "11"],
            "--horizon: error[run-option]: --horizon 11 s must be within 0..10 s",
        ),
    ],
)
@pytest.mark.parametrize("command", ["run", "sweep"])
def test_a_bad_predictor_or_horizon_is_a_located_error_and_nothing_runs(
    tmp_path, command, args, expected
):
    out = tmp_path / "out"
    extra = ["--segment", "transfer-A-C"] if command == "sweep" else []
    result = runner.invoke(
        app, [command, str(example_plan_file()), "--out", str(out), *extra, *args]
    )
    assert result.exit_code == 1
    assert expected in result.output
    assert not out.exists()


@pytest.mark.slow
def test_a_run_with_prediction_records_it_in_the_summary(tmp_path):
    out = tmp_path / "run"
    result = runner.invoke(
        app,
        [
            "run",
            str(example_plan_file()),
            "--human",
            str(EXAMPLES / "traces" / "case2.csv"),
            "--out",
            str(out),
            "--confirm-after",
            "2",
            "--predict",
            "constant_velocity",
            "--horizon",
            "0.5",
            "--quiet",
        ],
    )
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["prediction"]["predict"] == "constant_velocity"
    assert summary["prediction"]["horizon"] == 0.5
    stops = [json.loads(line) for line in (out / "events.jsonl").read_text().splitlines()]
    assert all("predicted" in e for e in stops if e["type"] == "stop")
