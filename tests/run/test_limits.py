"""The commanded joints keep the robot's limits at every cycle, as a drive sees them.

A drive receives positions every cycle; its velocity and acceleration are their finite
differences. The property is checked from telemetry.csv over random obstructions (stops that
begin while the path accelerates, resumes, switches onto detours) and random emergency stops
(the fail-safe's stop).
"""

from __future__ import annotations

import csv

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from paci_cli.human.sensor import EmulatedSensor, SensorOptions
from paci_cli.human.synth import Obstruction, synthesize
from paci_cli.human.trace import load_trace, write_trace
from paci_cli.run.loop import RunOptions, run_plan
from paci_cli.run.recorder import RunRecorder
from tests.run.helpers import RecordingBackend, example_plan

ROUNDING = 4 * 0.5e-9 / 0.01**2
"""Largest error of a second difference of telemetry's positions (9 decimals) [rad/s²]."""


def telemetry_joints(run_dir):
    with (run_dir / "telemetry.csv").open() as f:
        rows = list(csv.DictReader(f))
    columns = [c for c in rows[0] if c.startswith("q") and c[1:].isdigit()]
    t = np.array([float(r["time"]) for r in rows])
    q = np.array([[float(r[c]) for c in columns] for r in rows])
    return t, q


def assert_within_limits(run_dir, plan):
    t, q = telemetry_joints(run_dir)
    if len(t) < 3:  # ended at once (the forearm started inside the emergency distance)
        return
    dt = float(t[1] - t[0])
    v = np.diff(q, axis=0) / dt
    a = np.diff(v, axis=0) / dt
    v_max = np.array(plan.robot.limits.velocity)
    a_max = np.array(plan.robot.limits.acceleration)
    over_v = np.abs(v) - v_max
    over_a = np.abs(a) - a_max - ROUNDING
    assert over_v.max() <= 2 * 0.5e-9 / dt, f"velocity over the limit by {over_v.max():.3g} rad/s"
    worst = np.unravel_index(np.argmax(over_a), over_a.shape)
    assert over_a.max() <= 0.0, (
        f"acceleration over the limit by {over_a.max():.3g} rad/s² at t = {t[worst[0] + 1]:.2f} s "
        f"(joint {worst[1] + 1})"
    )


scenario = st.fixed_dictionaries(
    {
        "segment": st.sampled_from(["approach-A", "transfer-A-C", "lift-A", "transfer-C-B"]),
        "at": st.floats(0.1, 0.9),
        "start": st.floats(-0.5, 3.0),
        "duration": st.floats(0.3, 15.0),
        "noise": st.sampled_from([0.0, 0.01]),
        "rate": st.sampled_from([5.0, 10.0, 30.0]),
        "seed": st.integers(0, 1000),
        "estop": st.one_of(st.none(), st.floats(0.5, 25.0)),
    }
)


@settings(
    max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(s=scenario)
def test_commanded_accelerations_never_exceed_the_limits(tmp_path, s):
    plan, robot = example_plan()
    obstruction = Obstruction(s["segment"], at=s["at"], start=s["start"], duration=s["duration"])
    rows = synthesize(plan, robot, obstruction)
    if s["estop"] is not None:
        rows = sorted([*rows, (s["estop"], "", (), 0.0, "estop")], key=lambda r: (r[0], r[4] != ""))
    write_trace(tmp_path / "t.csv", rows)
    trace = load_trace(tmp_path / "t.csv")
    sensor = EmulatedSensor(trace, SensorOptions(rate=s["rate"], noise=s["noise"], seed=s["seed"]))
    out = tmp_path / "run"
    run_plan(
        plan,
        robot,
        sensor,
        trace.estops(),
        trace.confirms(),
        RecordingBackend(),
        RunOptions(confirm_after=2.0, seed=s["seed"]),
        RunRecorder(out, robot.joint_names),
    )
    assert_within_limits(out, plan)


def test_the_paper_cases_keep_the_limits(tmp_path):
    """Cases 1–3 and case 3 waiting, as `make demo` runs them."""
    plan, robot = example_plan()
    for name, obstruction, behaviors in [
        ("case1", None, {}),
        ("case2", Obstruction("transfer-A-C", at=0.5, start=0.5, duration=2.5), {}),
        ("case3", Obstruction("transfer-A-C", at=0.5, start=0.5, duration=15.0), {}),
        (
            "case3-waiting",
            Obstruction("transfer-A-C", at=0.5, start=0.5, duration=15.0),
            {"transfer-A-C": "unlimited_time_stop"},
        ),
    ]:
        write_trace(tmp_path / f"{name}.csv", synthesize(plan, robot, obstruction))
        trace = load_trace(tmp_path / f"{name}.csv")
        out = tmp_path / name
        result = run_plan(
            plan,
            robot,
            EmulatedSensor(trace, SensorOptions()),
            trace.estops(),
            trace.confirms(),
            RecordingBackend(),
            RunOptions(confirm_after=2.0, behaviors=behaviors),
            RunRecorder(out, robot.joint_names),
        )
        assert result.status == "completed", name
        assert_within_limits(out, plan)
