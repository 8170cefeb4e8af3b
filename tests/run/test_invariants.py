"""Safety invariants as property tests over random obstructions, sensor settings and seeds."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from paci_cli.human.sensor import SensorOptions, SensorReading
from paci_cli.human.synth import Obstruction
from paci_cli.kin.collision import CapsuleSet, DistanceQuery
from paci_cli.run.loop import RunOptions, run_plan
from tests.run.helpers import RecordingBackend, example_plan, run_case

MOVING = ["approach-A", "transfer-A-C", "lift-A", "transfer-C-B", "clear-area", "home"]

scenario = st.fixed_dictionaries(
    {
        "segment": st.sampled_from(MOVING),
        "at": st.floats(0.2, 0.8),
        "start": st.floats(-0.5, 2.0),
        "duration": st.floats(0.5, 8.0),
        "noise": st.sampled_from([0.0, 0.005, 0.01]),
        "rate": st.sampled_from([5.0, 10.0]),
        "seed": st.integers(0, 1000),
    }
)
SETTINGS = settings(
    max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)


def _run(plan, robot, tmp_path, s, **options):
    obstruction = Obstruction(s["segment"], at=s["at"], start=s["start"], duration=s["duration"])
    sensor = SensorOptions(rate=s["rate"], noise=s["noise"], seed=s["seed"])
    return run_case(
        plan,
        robot,
        tmp_path,
        obstruction,
        RunOptions(confirm_after=2.0, seed=s["seed"], **options),
        sensor,
    )


@pytest.mark.slow
@SETTINGS
@given(s=scenario)
def test_commands_keep_the_joint_limits_and_stops_hold_still(tmp_path, s):
    plan_a, robot_a = example_plan()
    _, backend = _run(plan_a, robot_a, tmp_path, s)
    q = np.array([c[0] for c in backend.log])
    qd = np.array([c[1] for c in backend.log])
    v = np.array(plan_a.robot.limits.velocity)
    a = np.array(plan_a.robot.limits.acceleration)
    assert np.all(np.abs(qd) <= v * 1.0001)
    # velocity changes between cycles within the acceleration limits (5 % for sampling)
    assert np.all(np.abs(np.diff(qd, axis=0)) / 0.01 <= a * 1.05)
    # the position follows the commanded velocity (no jumps)
    assert np.all(np.abs(np.diff(q, axis=0)) <= v * 0.01 * 1.05 + 1e-9)
    # while stopped (zero commanded velocity), the robot does not move
    still = np.all(qd[1:] == 0.0, axis=1) & np.all(qd[:-1] == 0.0, axis=1)
    assert np.all(np.abs(np.diff(q, axis=0))[still] <= 1e-12)


@pytest.mark.slow
@SETTINGS
@given(s=scenario)
def test_a_replanned_path_keeps_out_of_the_inflated_volume(tmp_path, s):
    plan_a, robot_a = example_plan()
    s = {**s, "duration": 15.0, "segment": "transfer-A-C"}
    result, _ = _run(plan_a, robot_a, tmp_path, s)
    query = DistanceQuery(robot_a, payload_radius=0.0)
    for _, capsules, inflation, path in result.context.detours:
        query.set_capsules(capsules)
        assert min(query.distance(q) for q in path[::3]) >= inflation - 0.01


@SETTINGS
@given(s=scenario, when=st.floats(1.0, 30.0))
def test_after_an_emergency_stop_nothing_moves(tmp_path, s, when):
    plan_a, robot_a = example_plan()
    obstruction = Obstruction(s["segment"], at=s["at"], start=s["start"], duration=s["duration"])
    result, backend = run_case(
        plan_a,
        robot_a,
        tmp_path,
        obstruction,
        RunOptions(confirm_after=2.0),
        extra_rows=[(when, "", (), 0.0, "estop")],
    )
    assert result.status == "failsafe" and result.exit_code == 4
    failsafe = next(e for e in result.events if e["type"] == "failsafe")
    # the e-stop (or an earlier emergency: the forearm may reach into the robot) stops it
    assert failsafe["time"] <= when + 0.01 + 1e-9
    k = round(failsafe["time"] * 100)
    tail = np.array([c[1] for c in backend.log[k:]])
    stopped = int(np.argmax(np.all(tail == 0.0, axis=1)))
    assert np.all(tail[stopped:] == 0.0)
    q = np.array([c[0] for c in backend.log[k + stopped :]])
    assert np.all(np.abs(q - q[0]) <= 1e-12)


def test_a_stale_part_ends_the_run_in_fail_safe_within_stale_after(plan_a, robot_a, tmp_path):
    from paci_cli.human.synth import synthesize
    from paci_cli.human.trace import load_trace, write_trace

    rows = [r for r in synthesize(plan_a, robot_a) if not (r[1] == "forearm" and r[0] > 6.0)]
    write_trace(tmp_path / "stale.csv", rows)
    trace = load_trace(tmp_path / "stale.csv")
    from paci_cli.backends.sim import SimBackend
    from paci_cli.human.sensor import EmulatedSensor

    sensor = EmulatedSensor(trace, SensorOptions(stale_after=0.5))
    result = run_plan(
        plan_a, robot_a, sensor, [], trace.confirms(), SimBackend(), RunOptions(confirm_after=2.0)
    )
    assert result.status == "failsafe"
    failsafe = next(e for e in result.events if e["type"] == "failsafe")
    assert "not refreshed" in failsafe["reason"]
    assert (
        6.0 < failsafe["time"] <= 6.0 + 0.5 + 0.2 + 0.01 + 1e-9
    )  # stale_after + sensor period + a cycle


class NaNSensor:
    """A scripted sensor double whose readings turn invalid (NaN) at ``when``."""

    noise = 0.0

    def __init__(self, when: float):
        self.when = when

    def read(self, t: float) -> SensorReading:
        value = math.nan if t >= self.when else 2.0
        capsules = CapsuleSet(
            np.array([[value, 0.0, 0.3]]), np.array([[value, 0.1, 0.3]]), np.array([0.05])
        )
        return SensorReading(int(t * 5), t, ("forearm",), capsules, None)


def test_an_invalid_reading_ends_the_run_in_fail_safe(plan_a, robot_a):
    backend = RecordingBackend()
    result = run_plan(
        plan_a, robot_a, NaNSensor(2.0), [], [], backend, RunOptions(confirm_after=2.0)
    )
    assert result.status == "failsafe"
    failsafe = next(e for e in result.events if e["type"] == "failsafe")
    assert failsafe["time"] <= 2.0 + 0.01 + 1e-9


@settings(
    max_examples=5, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(s=scenario)
def test_same_inputs_and_seed_give_identical_outputs(tmp_path, s):
    plan_a, robot_a = example_plan()
    s = {**s, "segment": "transfer-A-C", "duration": 12.0}
    one, b1 = _run(plan_a, robot_a, tmp_path, s)
    two, b2 = _run(plan_a, robot_a, tmp_path, s)
    assert one.events == two.events
    assert all(np.array_equal(x[0], y[0]) for x, y in zip(b1.log, b2.log, strict=True))
    assert one.summary == two.summary


def test_the_long_obstruction_is_gone_around_with_the_clearance_kept(tmp_path):
    plan_a, robot_a = example_plan()
    s = {
        "segment": "transfer-A-C",
        "at": 0.5,
        "start": 0.5,
        "duration": 15.0,
        "noise": 0.01,
        "rate": 5.0,
        "seed": 0,
    }
    result, _ = _run(plan_a, robot_a, tmp_path, s)
    assert result.context.detours, "case 3 must go around"
    query = DistanceQuery(robot_a, payload_radius=0.0)
    for _, capsules, inflation, path in result.context.detours:
        query.set_capsules(capsules)
        assert min(query.distance(q) for q in path) >= inflation - 0.005


class BrokenBackend(RecordingBackend):
    """A backend whose command path fails after a while (an internal error)."""

    def write_command(self, q, qd):
        if len(self.log) > 300:
            raise RuntimeError("link lost")
        super().write_command(q, qd)


def test_an_internal_error_ends_the_run_in_fail_safe(tmp_path):
    from paci_cli.human.sensor import EmulatedSensor
    from paci_cli.human.synth import synthesize
    from paci_cli.human.trace import load_trace, write_trace

    plan_a, robot_a = example_plan()
    write_trace(tmp_path / "t.csv", synthesize(plan_a, robot_a))
    trace = load_trace(tmp_path / "t.csv")
    result = run_plan(
        plan_a,
        robot_a,
        EmulatedSensor(trace),
        [],
        trace.confirms(),
        BrokenBackend(),
        RunOptions(confirm_after=2.0),
    )
    assert result.status == "failsafe" and result.exit_code == 4
    assert "internal error: RuntimeError: link lost" in result.summary.reason
