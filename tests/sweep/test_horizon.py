"""The prediction horizon as a sweep axis (issue 19 item 5)."""

from __future__ import annotations

import json

import pytest

from paci_cli.api import run_sweep
from paci_cli.errors import UserError
from paci_cli.human.prediction.separation import PredictionOverride
from paci_cli.human.synth import Obstruction
from paci_cli.sweep.executors import InProcess
from paci_cli.sweep.grid import parse_axis
from paci_cli.sweep.results import read_rows
from paci_cli.sweep.study import SweepOptions

SEGMENT = "transfer-A-C"
FAST = Obstruction(SEGMENT, at=0.5, start=1.0, duration=3.0, speed=1.0, distance=0.6)


@pytest.fixture(scope="module")
def plan_file():
    from tests.run.helpers import example_plan_file

    return example_plan_file()


def test_the_horizon_axis_parses_and_refuses_what_a_task_file_refuses():
    axis = parse_axis("horizon=0:1.0:6", 1)
    assert axis.values == (0.0, 0.2, 0.4, 0.6, 0.8, 1.0)
    with pytest.raises(UserError) as err:
        parse_axis("horizon=0.5,-0.1", 2)
    (d,) = err.value.diagnostics
    assert (d.line, d.col, d.code) == (2, 13, "sweep-grid")
    assert "the horizon must be within 0..10 s, not -0.1" in d.message
    with pytest.raises(UserError, match="not 12"):
        parse_axis("horizon=12", 1)


def test_a_swept_horizon_without_a_predictor_is_refused_before_running(plan_file, tmp_path):
    options = SweepOptions(segments=(SEGMENT,), grid=("horizon=0,0.5",), obstruction=FAST)
    with pytest.raises(UserError) as err:
        run_sweep(plan_file, tmp_path / "s", options, InProcess())
    (d,) = err.value.diagnostics
    assert "no swept segment predicts" in d.message
    assert d.hint == "give a predictor: --predict constant_velocity or --predict kalman"
    assert not (tmp_path / "s").exists()
    both = SweepOptions(
        segments=(SEGMENT,),
        grid=("horizon=0,0.5",),
        obstruction=FAST,
        prediction=PredictionOverride("kalman", 0.3),
    )
    with pytest.raises(UserError, match="not both"):
        run_sweep(plan_file, tmp_path / "s", both, InProcess())


@pytest.mark.slow
def test_a_longer_horizon_stops_a_fast_approach_at_a_larger_separation(plan_file, tmp_path):
    options = SweepOptions(
        segments=(SEGMENT,),
        grid=("horizon=0,0.6",),
        repeats=2,
        seed=1,
        obstruction=FAST,
        prediction=PredictionOverride("constant_velocity", None),
    )
    out = tmp_path / "s"
    run_sweep(plan_file, out, options, InProcess())
    rows = [dict(r) for r in read_rows(out / "results.csv")]
    assert [r["horizon"] for r in rows] == ["0.0", "0.0", "0.6", "0.6"]
    assert all(r["status"] == "completed" for r in rows)
    for now, ahead in zip(rows[:2], rows[2:], strict=True):
        assert float(ahead["first_stop_separation"]) > float(now["first_stop_separation"])
        assert float(ahead["first_stop_time"]) < float(now["first_stop_time"])
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["prediction"] == {"predictor": "constant_velocity", "horizon": None}
