"""Cycles of a robot held at rest take a short way with exactly the outcome of full cycles.

``RunOptions(shortcut_rest=True)`` (the default) lets a segment skip the controller's update
and the follower's step while the robot rests and neither can change anything
(``Controller.resting``); with ``False`` every cycle runs in full. The two must give the same
run directory byte for byte, the same events and summary, and the same per-cycle view a sweep
row is made of, over random obstructions (forearm across a path, for a while or for good),
sensor settings, seeds, behaviours, e-stops and waits.
"""

from __future__ import annotations

import functools
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from paci_cli.backends.sim import SimBackend
from paci_cli.human.sensor import EmulatedSensor, SensorOptions
from paci_cli.human.synth import Obstruction, synthesize
from paci_cli.human.trace import trace_from_rows
from paci_cli.run.loop import RunOptions, run_plan
from paci_cli.run.recorder import RunRecorder
from paci_cli.sweep.execution import subplan
from tests.run.helpers import example_plan

RUN_FILES = ("summary.json", "events.jsonl", "telemetry.csv", "sensed.csv")
SEGMENTS = {
    "transfer": ("transfer-A-C",),
    "wait": ("retreat-C", "inspect-pair", "descend-sub"),
    "restrictive": ("descend-C", "release-C"),
}


@functools.cache
def _part(which: str):
    plan, robot = example_plan()
    return subplan(plan, SEGMENTS[which]), robot


def _run(plan, robot, trace, sensor, options, out: Path):
    seen: list[tuple[float, str, str, float]] = []

    def on_cycle(t, segment, distance):
        seen.append((t, segment.segment.id, segment.active_name, distance))

    recorder = RunRecorder(out, robot.joint_names)
    result = run_plan(
        plan,
        robot,
        EmulatedSensor(trace, sensor),
        trace.estops(),
        trace.confirms(),
        SimBackend(),
        options,
        recorder,
        on_cycle,
    )
    files = {name: (out / name).read_bytes() for name in RUN_FILES}
    return files, result.events, seen


@settings(
    max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    which=st.sampled_from(sorted(SEGMENTS)),
    at=st.floats(0.1, 0.9),
    start=st.floats(-0.5, 2.0),
    duration=st.sampled_from([0.5, 2.0, 6.0, 15.0]),
    speed=st.sampled_from([None, 0.2, 1.0]),
    rate=st.sampled_from([2.5, 5.0, 10.0]),
    noise=st.sampled_from([0.0, 0.01, 0.03]),
    latency=st.sampled_from([0.0, 0.15]),
    seed=st.integers(0, 2**16),
    behavior=st.sampled_from([None, "unlimited_time_stop", "limited_time_stop"]),
    estop=st.one_of(st.none(), st.floats(0.5, 12.0)),
    control=st.sampled_from([100.0, 50.0]),
)
def test_resting_shortcut_changes_nothing(
    tmp_path_factory,
    which,
    at,
    start,
    duration,
    speed,
    rate,
    noise,
    latency,
    seed,
    behavior,
    estop,
    control,
):
    plan, robot = _part(which)
    target = plan.segments[0].id
    obstruction = Obstruction(target, at=at, start=start, duration=duration, speed=speed)
    rows = synthesize(plan, robot, obstruction, confirm_after=2.0, tail=20.0)
    if estop is not None:
        rows = sorted([*rows, (estop, "", (), 0.0, "estop")], key=lambda r: (r[0], r[4] != ""))
    trace = trace_from_rows(rows)
    sensor = SensorOptions(rate=rate, noise=noise, latency=latency, seed=seed)
    behaviors = {target: behavior} if behavior and which == "transfer" else {}
    folder = tmp_path_factory.mktemp("rest")
    outcomes = [
        _run(
            plan,
            robot,
            trace,
            sensor,
            RunOptions(
                rate=control,
                seed=seed,
                confirm_after=2.0,
                behaviors=behaviors,
                shortcut_rest=shortcut,
                max_time=40.0,
            ),
            folder / f"run-{shortcut}",
        )
        for shortcut in (False, True)
    ]
    full, short = outcomes
    assert full[0] == short[0]  # the run directory, byte for byte
    assert full[1] == short[1]
    assert full[2] == short[2]


def test_a_held_robot_takes_the_short_way(tmp_path):
    """The forearm stays across the path: most cycles of the wait are rested the short way."""
    plan, robot = _part("transfer")
    obstruction = Obstruction(plan.segments[0].id, at=0.5, start=1.0, duration=15.0)
    trace = trace_from_rows(synthesize(plan, robot, obstruction, confirm_after=2.0, tail=5.0))
    counts = {}
    for shortcut in (False, True):
        result = run_plan(
            plan,
            robot,
            EmulatedSensor(trace, SensorOptions(seed=1)),
            [],
            [],
            SimBackend(),
            RunOptions(
                seed=1,
                shortcut_rest=shortcut,
                behaviors={plan.segments[0].id: "unlimited_time_stop"},
            ),
        )
        counts[shortcut] = (result.context.diagnostics.rested_cycles, result.summary.cycles)
    assert counts[False][0] == 0
    rested, cycles = counts[True]
    assert cycles == counts[False][1]
    assert rested > cycles / 2  # held for most of the 15 s
