"""Predicted human motion in the online module: earlier stops, and nothing changes without it."""

from __future__ import annotations

import functools

import pytest

from paci_cli.api import run_plan_files
from paci_cli.human.prediction.separation import PredictionOverride
from paci_cli.human.sensor import SensorOptions
from paci_cli.human.synth import Obstruction, synthesize
from paci_cli.human.trace import trace_from_rows
from paci_cli.plan.model import BehaviorRef
from paci_cli.run.loop import RunOptions, simulate
from paci_cli.sweep.execution import subplan
from tests.conftest import EXAMPLES
from tests.run.helpers import example_plan, example_plan_file
from tests.run.test_determinism import RUN_FILES

SEGMENT = "transfer-A-C"


@functools.cache
def fast_approach(speed: float = 1.0):
    """Segment 5 alone; the forearm slides onto its path at ``speed`` [m/s] from 0.6 m."""
    plan, robot = example_plan()
    part = subplan(plan, (SEGMENT,))
    obstruction = Obstruction(SEGMENT, at=0.5, start=1.0, duration=3.0, speed=speed, distance=0.6)
    return part, robot, trace_from_rows(synthesize(part, robot, obstruction, confirm_after=2.0))


def first_stop(prediction, seed=0, speed=1.0):
    part, robot, trace = fast_approach(speed)
    options = RunOptions(confirm_after=2.0, seed=seed, prediction=prediction)
    result = simulate(part, robot, trace, SensorOptions(seed=seed), options)
    assert result.status == "completed"
    stops = [e for e in result.events if e["type"] == "stop"]
    assert stops, "the forearm across the path stops the robot"
    return result, stops[0]


@pytest.mark.slow
@pytest.mark.parametrize("predictor", ["constant_velocity", "kalman"])
@pytest.mark.parametrize("seed", [0, 1])
def test_a_fast_approach_stops_the_robot_earlier_and_farther_with_prediction(predictor, seed):
    _, plain = first_stop(None, seed)
    result, predicted = first_stop(PredictionOverride(predictor, 0.4), seed)
    assert predicted["time"] < plain["time"]
    assert predicted["distance"] > plain["distance"]  # the sensed separation when at rest
    assert predicted["predicted"] <= predicted["distance"]
    assert "predicted" not in plain
    summary = result.summary.prediction
    assert summary is not None and summary.predict == predictor and summary.horizon == 0.4
    (errors,) = summary.errors
    assert {p.part for p in errors.parts} == {"forearm", "torso"}
    assert all(p.samples > 0 and 0 <= p.mean <= p.max for p in errors.parts)


@pytest.mark.slow
def test_a_longer_horizon_stops_no_later():
    times = [first_stop(PredictionOverride("constant_velocity", h))[1]["time"] for h in (0.2, 0.6)]
    assert times[1] <= times[0]


@pytest.mark.slow
@pytest.mark.parametrize(
    "prediction",
    [PredictionOverride("none", 1.0), PredictionOverride("kalman", 0.0), PredictionOverride()],
    ids=["predictor-none", "horizon-0", "no-override"],
)
def test_no_predictor_or_a_zero_horizon_gives_byte_identical_run_directories(tmp_path, prediction):
    def run(name, options):
        out = tmp_path / name
        run_plan_files(
            example_plan_file(),
            EXAMPLES / "traces" / "case2.csv",
            out,
            options,
            SensorOptions(seed=3),
        )
        return {f: (out / f).read_bytes() for f in RUN_FILES}

    today = run("today", RunOptions(confirm_after=2.0, seed=3))
    inactive = run("inactive", RunOptions(confirm_after=2.0, seed=3, prediction=prediction))
    for name in RUN_FILES:
        assert inactive[name] == today[name], f"{name} differs"
    assert b'"prediction"' not in today["summary.json"]


def test_a_plan_without_prediction_serialises_as_before():
    ref = BehaviorRef(
        kind="limited_time_stop",
        controllers=[],
        costs={},
        reaction_distance=0.15,
        inflation_radius=0.1,
        emergency_distance=0.03,
        alert_distance=0.3,
    )
    assert "predictor" not in ref.model_dump(mode="json")
    assert "horizon" not in ref.model_dump(mode="json")
    used = ref.model_copy(update={"predictor": "kalman", "horizon": 0.5}).model_dump(mode="json")
    assert (used["predictor"], used["horizon"]) == ("kalman", 0.5)
    assert BehaviorRef.model_validate(used).horizon == 0.5
