"""Work the loop does ahead of the cycle that needs it changes no reading, command or file.

The next segment's run is made in a quiet cycle of the current segment and begun when its
segment starts; the emulated sensor makes the next sample's noise generator in its parts over
the cycles of a hold. Runs with both on must write the run directory of runs without them,
byte for byte, over random obstructions, sensor settings, e-stops and waits.
"""

from __future__ import annotations

import functools
import math
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from paci_cli.backends.sim import SimBackend
from paci_cli.human.sensor import EMPTY, EmulatedSensor, SensorOptions, SensorReading
from paci_cli.human.synth import Obstruction, synthesize
from paci_cli.human.trace import trace_from_rows
from paci_cli.run import loop
from paci_cli.run.loop import RunOptions, run_plan
from paci_cli.run.recorder import RunRecorder
from paci_cli.sweep.execution import subplan
from tests.run.helpers import example_plan

RUN_FILES = ("summary.json", "events.jsonl", "telemetry.csv", "sensed.csv")
SEGMENTS = ("lift-A", "transfer-A-C", "descend-C", "release-C", "retreat-C", "inspect-pair")


@functools.cache
def _part() -> tuple[Any, Any]:
    plan, robot = example_plan()
    return subplan(plan, SEGMENTS), robot


class _Fresh(EmulatedSensor):
    """The emulated sensor without work ahead: every sample made in the cycle it arrives."""

    def read(self, t: float) -> SensorReading:
        o = self.options
        k = math.floor((t - o.latency) * o.rate + 1e-9)
        if k < 0:
            return SensorReading(-1, 0.0, (), EMPTY, None)
        if self._cached is None or self._cached.sample != k:
            self._cached = self._reading(k)
        return self._cached


def _run(trace: Any, sensor: SensorOptions, options: RunOptions, out: Path, ahead: bool) -> Any:
    plan, robot = _part()
    made: list[str] = []
    if ahead:
        source: EmulatedSensor = EmulatedSensor(trace, sensor)
    else:
        source = _Fresh(trace, sensor)
    original = loop.OnlineRun.advance

    def advance(self: loop.OnlineRun, t: float) -> Any:
        if not ahead:
            self.quiet = False  # the next segment's run is made when its segment starts
        before = self.next_run
        ended = original(self, t)
        if self.next_run is not None and self.next_run is not before:
            made.append(self.next_run.segment.id)
        return ended

    loop.OnlineRun.advance = advance  # type: ignore[method-assign]
    try:
        result = run_plan(
            plan,
            robot,
            source,
            trace.estops(),
            trace.confirms(),
            SimBackend(),
            options,
            RunRecorder(out, robot.joint_names),
        )
    finally:
        loop.OnlineRun.advance = original  # type: ignore[method-assign]
    files = {name: (out / name).read_bytes() for name in RUN_FILES}
    return files, result.events, made


@settings(
    max_examples=10, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    at=st.floats(0.1, 0.9),
    start=st.floats(-0.5, 2.0),
    duration=st.sampled_from([0.5, 3.0, 15.0]),
    rate=st.sampled_from([2.5, 5.0, 30.0]),
    noise=st.sampled_from([0.0, 0.01]),
    latency=st.sampled_from([0.0, 0.15]),
    seed=st.integers(0, 2**16),
    estop=st.one_of(st.none(), st.floats(0.5, 12.0)),
)
def test_work_made_ahead_changes_nothing(
    tmp_path_factory: pytest.TempPathFactory,
    at: float,
    start: float,
    duration: float,
    rate: float,
    noise: float,
    latency: float,
    seed: int,
    estop: float | None,
) -> None:
    plan, robot = _part()
    obstruction = Obstruction("transfer-A-C", at=at, start=start, duration=duration)
    rows = synthesize(plan, robot, obstruction, confirm_after=2.0, tail=5.0)
    if estop is not None:
        rows = sorted([*rows, (estop, "", (), 0.0, "estop")], key=lambda r: (r[0], r[4] != ""))
    trace = trace_from_rows(rows)
    sensor = SensorOptions(rate=rate, noise=noise, latency=latency, seed=seed)
    options = RunOptions(seed=seed, confirm_after=2.0, max_time=60.0)
    folder = tmp_path_factory.mktemp("ahead")
    fresh = _run(trace, sensor, options, folder / "fresh", ahead=False)
    made = _run(trace, sensor, options, folder / "ahead", ahead=True)
    assert fresh[0] == made[0]  # the run directory, byte for byte
    assert fresh[1] == made[1]
    assert fresh[2] == []


def test_the_next_segments_are_made_ahead(tmp_path: Path) -> None:
    """Every segment after the first of an undisturbed run is made in a quiet cycle before."""
    plan, robot = _part()
    trace = trace_from_rows(synthesize(plan, robot, None, confirm_after=2.0, tail=5.0))
    _, events, made = _run(trace, SensorOptions(), RunOptions(), tmp_path / "run", ahead=True)
    assert made == list(SEGMENTS[1:])
    assert [e["segment"] for e in events if e["type"] == "segment_start"] == list(SEGMENTS)
