"""Work made ahead of the cycle that needs it gives the same numbers as made in that cycle.

The loop spreads a sensor sample's cost over the cycles of the hold before it (the sensor makes
the next reading ahead, the distance query the capsules' placements), makes the follower's
tables before the loop and formats events at the recorder's flush; none of it may change a
reading, a distance, a command or a file.
"""

from __future__ import annotations

import gc
import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.human.sensor import EmulatedSensor, SensorOptions, SensorReading
from paci_cli.human.trace import load_trace
from paci_cli.kin.collision import CapsuleSet, DistanceQuery
from paci_cli.run.follower import Follower, Reference, prepare
from paci_cli.run.recorder import RunRecorder

CASE3 = Path(__file__).parent.parent / "examples" / "traces" / "case3.csv"


def _same(a: SensorReading, b: SensorReading) -> bool:
    return (
        (a.sample, a.stamp, a.names, a.fault) == (b.sample, b.stamp, b.names, b.fault)
        and np.array_equal(a.capsules.starts, b.capsules.starts)
        and np.array_equal(a.capsules.ends, b.capsules.ends)
        and np.array_equal(a.capsules.radii, b.capsules.radii)
    )


@settings(max_examples=25, deadline=None)
@given(
    rate=st.sampled_from([2.5, 5.0, 10.0, 30.0, 100.0, 250.0]),
    noise=st.sampled_from([0.0, 0.01, 0.03]),
    latency=st.sampled_from([0.0, 0.15]),
    stale_after=st.sampled_from([None, 0.5]),
    seed=st.integers(0, 1000),
    start=st.integers(0, 3000),
)
def test_a_sensor_read_every_cycle_gives_what_a_fresh_sensor_gives(
    rate, noise, latency, stale_after, seed, start
):
    trace = load_trace(CASE3)
    options = SensorOptions(rate, noise, latency, stale_after, seed)
    sensor = EmulatedSensor(trace, options)
    for k in range(start, start + 120):  # 100 Hz control cycles
        t = k * 0.01
        reading = sensor.read(t)
        assert _same(reading, EmulatedSensor(trace, options).read(t)), t


@pytest.mark.parametrize("noise", [0.0, 0.01])
def test_a_held_sample_has_the_next_one_made_ahead(noise):
    sensor = EmulatedSensor(load_trace(CASE3), SensorOptions(rate=5.0, noise=noise, seed=3))
    first = sensor.read(1.0)
    assert sensor.upcoming is None  # a new sample costs its own cycle only
    steps = 0
    while sensor.upcoming is None:  # one step per held read: generator parts, then the reading
        assert sensor.read(1.01 + 0.001 * steps) is first
        steps += 1
    assert steps == (4 if noise else 1)
    upcoming = sensor.upcoming
    assert upcoming.sample == first.sample + 1
    assert _same(upcoming, EmulatedSensor(load_trace(CASE3), sensor.options).read(1.2))
    assert sensor.read(1.2) is upcoming  # the loop gets the very reading made ahead


def _capsules(seed: int, count: int) -> CapsuleSet:
    rng = np.random.default_rng(seed)
    starts = rng.uniform([0.3, -0.4, 0.0], [0.9, 0.4, 0.8], (count, 3))
    ends = starts + rng.uniform(-0.3, 0.3, (count, 3))
    if count > 1:
        ends[1] = starts[1]  # a degenerate capsule (a sphere)
    return CapsuleSet(starts, ends, rng.uniform(0.03, 0.2, count))


@pytest.mark.parametrize("prepared", [0, 1, 2, 3])
def test_placements_made_ahead_measure_the_same_distance(edo, prepared):
    rng = np.random.default_rng(11)
    plain, ahead = DistanceQuery(edo, 0.026), DistanceQuery(edo, 0.026)
    for sample in range(6):
        capsules = _capsules(sample, 3)
        for _ in range(prepared):
            ahead.prepare(capsules)
        plain.set_capsules(capsules)
        ahead.set_capsules(capsules)
        for _ in range(5):  # the same queries in the same order (coal warm-starts)
            q = rng.uniform(-1.5, 1.5, 6)
            assert ahead.distance(q) == plain.distance(q)


def test_placements_made_for_other_capsules_are_not_used(edo):
    plain, ahead = DistanceQuery(edo), DistanceQuery(edo)
    ahead.prepare(_capsules(1, 2))
    ahead.prepare(_capsules(1, 2))
    other = _capsules(2, 2)
    plain.set_capsules(other)
    ahead.set_capsules(other)
    q = np.zeros(6)
    assert ahead.distance(q) == plain.distance(q)


def _reference(n: int = 60) -> Reference:
    t = np.arange(n) * 0.01
    s = 0.5 - 0.5 * np.cos(np.pi * t / t[-1])
    q = np.outer(s, [0.8, -0.5, 0.3, 1.0, -0.2, 0.6])
    return Reference(t, q, np.gradient(q, 0.01, axis=0), np.zeros_like(q))


def test_a_prepared_reference_is_followed_with_the_same_commands():
    limits = np.full(6, 20.0)
    rates = [1.0] * 10 + [0.0] * 8 + [0.5] * 6 + [1.0] * 40
    plain = Follower(_reference(), limits)
    prepared_reference = _reference()
    prepare(prepared_reference, 0.01)
    ahead = Follower(prepared_reference, limits)
    for sigma in rates:
        a, b = plain.step(0.01, sigma), ahead.step(0.01, sigma)
        for x, y in zip(a, b, strict=True):
            assert np.array_equal(x, y)


def test_events_are_written_in_order_when_the_recorder_flushes(tmp_path):
    recorder = RunRecorder(tmp_path / "run", [f"j{i}" for i in range(6)])
    records = [
        {"time": 0.0, "segment": "a", "type": "segment_start", "behavior": "stop_and_go"},
        {"time": 0.5, "segment": "a", "type": "alert", "on": True, "distance": float("inf")},
        {"time": 1.0, "segment": "a", "type": "segment_end", "duration": 1.0},
    ]
    for record in records:
        recorder.event(record)
    recorder.flush()
    lines = (recorder.partial / "events.jsonl").read_text().splitlines()
    assert [json.loads(line) for line in lines] == [
        records[0],
        {**records[1], "distance": None},
        records[2],
    ]
    recorder.discard()


def test_a_run_leaves_the_garbage_collector_as_it_found_it(edo, tmp_path):
    from paci_cli.api import compile_task, run_plan_files
    from paci_cli.run.loop import RunOptions

    examples = Path(__file__).parent.parent / "examples"
    plan = tmp_path / "a.plan.json"
    compile_task(examples / "customization_a.yaml", plan)
    assert gc.isenabled()
    result = run_plan_files(plan, CASE3, None, RunOptions(confirm_after=2.0))
    assert result.status == "completed"
    assert gc.isenabled()
    gc.disable()
    try:
        run_plan_files(plan, CASE3, None, RunOptions(confirm_after=2.0, max_time=1.0))
        assert not gc.isenabled()
    finally:
        gc.enable()


def test_a_long_run_reaches_every_generation_of_the_collector():
    from paci_cli.run.loop import _generation

    reached = [_generation(n) for n in range(200)]
    assert reached.count(2) == 2 and reached.count(1) == 18
    assert all(g == 0 for n, g in enumerate(reached) if n % 10 != 9)
