"""Held cycles run at once (``paci_cli.run.hold``) give exactly the results of full cycles.

``RunOptions(fast_forward=True)`` (the default) runs the cycles of a robot held at rest beside
an unchanged sensor sample, with nothing due, at once; ``shortcut_rest=False`` runs every cycle
in full. Both must give the same run directory byte for byte, the same events and summary, the
same per-cycle view of a live callback, the same alert clock of a sweep row (told of held
cycles all at once) and the same summary without any observer — over random obstructions,
sensor settings, seeds, behaviours, cost tables, e-stops, waits and control rates.
"""

from __future__ import annotations

import functools
import json
import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from paci_cli.backends.sim import SimBackend
from paci_cli.controllers.base import Situation, leading
from paci_cli.controllers.replan import Replan
from paci_cli.controllers.stop_and_go import StopAndGo
from paci_cli.human.sensor import EmulatedSensor, SensorOptions
from paci_cli.human.synth import Obstruction, synthesize
from paci_cli.human.trace import trace_from_rows
from paci_cli.run.detours import Problem
from paci_cli.run.loop import RunOptions, run_plan
from paci_cli.run.recorder import RunRecorder
from paci_cli.sweep.execution import AlertClock, at_point, subplan
from tests.run.helpers import example_plan

RUN_FILES = ("summary.json", "events.jsonl", "telemetry.csv", "sensed.csv")
SEGMENTS = {
    "transfer": ("transfer-A-C",),
    "wait": ("retreat-C", "inspect-pair", "descend-sub"),
    "restrictive": ("descend-C", "release-C"),
    "non_restrictive": ("transfer-C-B",),
}
FULL = {"shortcut_rest": False}
SHORTCUT = {"fast_forward": False}
HELD: dict[str, bool] = {}


@functools.cache
def _part(which: str):
    plan, robot = example_plan()
    return subplan(plan, SEGMENTS[which]), robot


def _run(plan, robot, trace, sensor, options, out: Path | None, watch: bool):
    """One run: its files (when recorded), events, summary, per-cycle view and alert clock."""
    seen: list[tuple[float, str, str, float, float, tuple[float, ...]]] = []
    clock = AlertClock(1.0 / options.rate)

    def on_cycle(t, segment, distance):
        costs = tuple(segment.costs.values())
        seen.append(
            (t, segment.segment.id, segment.active_name, distance, segment.stats.delay, costs)
        )

    recorder = RunRecorder(out, robot.joint_names) if out is not None else None
    result = run_plan(
        plan,
        robot,
        EmulatedSensor(trace, sensor),
        trace.estops(),
        trace.confirms(),
        SimBackend(),
        options,
        recorder,
        on_cycle if watch else clock,
    )
    files = {name: (out / name).read_bytes() for name in RUN_FILES} if out is not None else {}
    summary = result.summary.model_dump(mode="json")
    return files, result.events, summary, seen, clock.cycles, result.context.diagnostics


def _trace(plan, robot, target, at, start, duration, speed, estop, confirms, distance=0.3):
    obstruction = (
        None
        if target is None
        else Obstruction(
            target, at=at, start=start, duration=duration, speed=speed, distance=distance
        )
    )
    rows = synthesize(plan, robot, obstruction, confirm_after=2.0, tail=20.0)
    if not confirms:
        rows = [r for r in rows if r[4] != "confirm"]
    if estop is not None:
        rows = sorted([*rows, (estop, "", (), 0.0, "estop")], key=lambda r: (r[0], r[4] != ""))
    return trace_from_rows(rows)


@settings(
    max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    which=st.sampled_from(["transfer", "transfer", "non_restrictive", "wait", "restrictive"]),
    at=st.floats(0.1, 0.9),
    start=st.floats(0.5, 3.0),
    duration=st.sampled_from([0.5, 2.0, 6.0, 15.0]),
    speed=st.sampled_from([None, 0.2, 0.2, 1.0]),
    reach=st.sampled_from([0.2, 0.3, 0.5]),
    clearance=st.sampled_from([None, 0.02, 0.06, 0.10]),
    inflation=st.sampled_from([0.05, 0.15, 0.25]),
    rate=st.sampled_from([2.5, 5.0, 10.0, 30.0]),
    noise=st.sampled_from([0.0, 0.01, 0.03]),
    latency=st.sampled_from([0.0, 0.15]),
    seed=st.integers(0, 2**16),
    behavior=st.sampled_from([None, "unlimited_time_stop", "limited_time_stop"]),
    estop=st.one_of(st.none(), st.none(), st.none(), st.floats(0.5, 12.0)),
    control=st.sampled_from([100.0, 50.0, 250.0]),
    confirm_after=st.sampled_from([2.0, None]),
    delay_cost=st.one_of(st.none(), st.floats(0.0, 3.0)),
)
def test_held_cycles_at_once_change_nothing(
    tmp_path_factory,
    which,
    at,
    start,
    duration,
    speed,
    reach,
    clearance,
    inflation,
    rate,
    noise,
    latency,
    seed,
    behavior,
    estop,
    control,
    confirm_after,
    delay_cost,
):
    plan, robot = _part(which)
    target = plan.segments[0].id
    confirms = confirm_after is None
    trace = _trace(plan, robot, target, at, start, duration, speed, estop, confirms, reach)
    point = {} if clearance is None else {"d": clearance, "R": inflation}  # a sweep's grid point
    if delay_cost is not None:  # another C_delay of stop and go: the switch comes at other times
        point["costs.stop_and_go.delay"] = delay_cost
    plan = at_point(plan, point)
    sensor = SensorOptions(rate=rate, noise=noise, latency=latency, seed=seed)
    behaviors = {target: behavior} if behavior and which == "transfer" else {}
    folder = tmp_path_factory.mktemp("held")

    def options(**switches: bool) -> RunOptions:
        return RunOptions(
            rate=control,
            seed=seed,
            confirm_after=confirm_after,
            behaviors=behaviors,
            max_time=40.0,
            **switches,
        )

    full = _run(plan, robot, trace, sensor, options(**FULL), folder / "full", True)
    held = _run(plan, robot, trace, sensor, options(**HELD), folder / "held", True)
    assert full[:4] == held[:4]  # run directory, events, summary, what a live view saw
    # a sweep's execution: no recorder, only the alert clock (told of held cycles at once)
    clock_full = _run(plan, robot, trace, sensor, options(**FULL), None, False)
    clock_held = _run(plan, robot, trace, sensor, options(**HELD), None, False)
    assert clock_full[1:3] == clock_held[1:3] == full[1:3]
    assert clock_full[4] == clock_held[4]
    assert clock_full[5].held_cycles == 0


def test_a_long_hold_takes_few_loop_cycles(tmp_path):
    """The forearm lies across the path for 15 s: most cycles of the hold run at once, and
    every variant (full, shortcut only, at once) gives the same directory and alert clock."""
    plan, robot = _part("transfer")
    target = plan.segments[0].id
    trace = _trace(plan, robot, target, 0.5, 1.0, 15.0, 0.2, None, False)
    sensor = SensorOptions(seed=3)
    runs = {}
    for name, switches in (("full", FULL), ("shortcut", SHORTCUT), ("held", HELD)):
        options = RunOptions(
            seed=3, confirm_after=2.0, behaviors={target: "unlimited_time_stop"}, **switches
        )
        runs[name] = _run(plan, robot, trace, sensor, options, tmp_path / name, False)
    assert runs["full"][:3] == runs["shortcut"][:3] == runs["held"][:3]
    assert runs["full"][4] == runs["shortcut"][4] == runs["held"][4] > 0
    diagnostics = runs["held"][5]
    cycles = runs["held"][2]["cycles"]
    assert runs["shortcut"][5].held_cycles == 0
    # 5 Hz samples at 100 Hz: of every 20 cycles of the hold one is a full cycle
    assert diagnostics.held_cycles > 0.8 * diagnostics.rested_cycles
    assert diagnostics.held_cycles > cycles / 2
    assert len(diagnostics.cycle_times) == cycles


def test_waits_and_back_offs_run_at_once(tmp_path):
    """A wait (nobody near, confirmed after 2 s or by the trace) and a failed replan's back-off
    are held cycles too; the results stay those of full cycles."""
    cases = [
        ("wait", 0.5, 15.0, 2.0),  # the forearm stays off the waiting robot's path
        ("wait", 0.5, 15.0, None),  # the trace's confirm events end the wait
        ("transfer", 0.5, 15.0, 2.0),
    ]
    for n, (which, at, duration, confirm_after) in enumerate(cases):
        plan, robot = _part(which)
        target = None if which == "wait" else plan.segments[0].id
        trace = _trace(plan, robot, target, at, 1.0, duration, 0.2, None, confirm_after is None)
        plan = at_point(plan, {"d": 0.06, "R": 0.25})
        runs = []
        for switches in (FULL, HELD):
            options = RunOptions(seed=5, confirm_after=confirm_after, max_time=40.0, **switches)
            runs.append(
                _run(
                    plan,
                    robot,
                    trace,
                    SensorOptions(seed=5),
                    options,
                    tmp_path / f"{n}{switches}",
                    True,
                )
            )
        assert runs[0][:4] == runs[1][:4]
        assert runs[1][5].held_cycles > 100, (which, runs[1][2]["status"])


def test_the_campaign_rows_are_the_same_at_once(tmp_path, monkeypatch):
    """A sweep execution of the paper campaign (approaching forearm) gives the same row."""
    import paci_cli.run.loop as loop
    from paci_cli.sweep.execution import Job, Scenario, execute, prepare
    from tests.run.helpers import example_plan_file

    plan_file = tmp_path / "a.plan.json"
    plan_file.write_bytes(example_plan_file().read_bytes())
    scenario = Scenario(
        str(plan_file),
        ("transfer-A-C",),
        obstruction=Obstruction(
            "transfer-A-C", at=0.5, start=1.0, duration=15, speed=0.2, distance=0.3
        ),
    )
    points = [(0.02, 0.05), (0.06, 0.15), (0.10, 0.25)]
    held = [
        execute(Job(scenario, p, {"d": d, "R": r}, 0, 11 + p)) for p, (d, r) in enumerate(points)
    ]
    monkeypatch.setattr(loop, "fast_forward", lambda run, limit: 0)  # every cycle in the loop
    looped = [
        execute(Job(scenario, p, {"d": d, "R": r}, 0, 11 + p)) for p, (d, r) in enumerate(points)
    ]
    prepare.cache_clear()
    assert json.dumps(held) == json.dumps(looped)  # nan as NaN, byte for byte
    assert max(row["stopped_time"] for row in held) > 10.0  # held across the path for long


# -- the controllers' counts are their own resting(), cycle by cycle ------------------------

times_strategy = st.lists(st.floats(0.0, 30.0), min_size=1, max_size=40).map(
    lambda ts: np.array(sorted(ts))
)


def _one_by_one(controller, times, distance, delays) -> int:
    for i, (t, delay) in enumerate(zip(times.tolist(), delays, strict=True)):
        if not controller.resting(Situation(t, distance, delay, True)):
            return i
    return len(times)


@given(
    times=times_strategy,
    distance=st.floats(0.0, 0.5),
    blocked=st.booleans(),
    since=st.one_of(st.none(), st.floats(0.0, 30.0)),
)
def test_stop_and_go_counts_as_it_rests(times, distance, blocked, since):
    segment = SimpleNamespace(distances=SimpleNamespace(reaction=0.15))
    controller = StopAndGo(segment)  # type: ignore[arg-type]
    controller.initialise(0.0)
    controller.blocked = blocked
    controller.clear_since = since
    delays = [0.0] * len(times)
    assert controller.rests(times, distance, delays) == _one_by_one(
        controller, times, distance, delays
    )


class _Segment:
    def __init__(self, moved: float):
        from paci_cli.run.replanning import OnlinePlanning

        self.distances = SimpleNamespace(inflation=0.1)
        self.online_planning = OnlinePlanning()
        self.noise_allowance = 0.005
        self.moved = moved

    def problem(self):
        from paci_cli.kin.collision import CapsuleSet

        x = 0.5 + self.moved
        return Problem(
            np.zeros(6),
            CapsuleSet(np.array([[x, 0.0, 0.1]]), np.array([[x, 0.2, 0.1]]), np.array([0.04])),
        )


@given(
    times=times_strategy,
    state=st.sampled_from(["stopping", "planning", "following"]),
    blocked=st.booleans(),
    next_attempt=st.floats(-1.0, 30.0),
    ready=st.one_of(st.none(), st.floats(0.0, 30.0)),
    failures=st.integers(0, 5),
    failed=st.booleans(),
    moved=st.sampled_from([0.0, 0.001, 0.2]),
)
def test_replan_counts_as_it_rests(
    times, state, blocked, next_attempt, ready, failures, failed, moved
):
    segment = _Segment(moved)
    controller = Replan(segment)  # type: ignore[arg-type]
    controller.initialise(0.0)
    controller.state = state
    controller.blocked = blocked
    controller.next_attempt = next_attempt
    controller.failures = failures
    controller.pending = None if ready is None else SimpleNamespace(ready=ready)  # type: ignore[assignment]
    controller.failed = _Segment(0.0).problem() if failed else None
    delays = [0.0] * len(times)
    assert controller.rests(times, 0.1, delays) == _one_by_one(controller, times, 0.1, delays)


def test_a_plugin_with_its_own_resting_is_asked_cycle_by_cycle():
    """A subclass that overrides ``resting`` (not ``rests``) is counted by its own promise."""

    class Brief(StopAndGo):
        def resting(self, situation: Situation) -> bool:
            return situation.t < 1.0

    segment = SimpleNamespace(distances=SimpleNamespace(reaction=0.15))
    controller = Brief(segment)  # type: ignore[arg-type]
    controller.initialise(0.0)
    times = np.array([0.5, 0.9, 1.0, 1.1])
    assert controller.rests(times, 0.05, [0.0] * 4) == 2


def test_leading_counts_the_first_true_values():
    assert leading(np.array([True, True, False, True])) == 2
    assert leading(np.array([True, True])) == 2
    assert leading(np.array([False])) == 0
    assert leading(np.array([], dtype=bool)) == 0


# -- the exact counts: time limits and the switching margin -----------------------------


@given(
    k=st.integers(0, 10**6),
    step=st.sampled_from([0.01, 0.02, 0.004, 1 / 30, 1e-4]),
    ahead=st.floats(-1.0, 50.0),
    limit=st.integers(0, 5000),
)
def test_before_counts_as_the_cycles_compare(k, step, ahead, limit):
    from paci_cli.run.hold import before

    end = k * step + ahead * step
    count = 0
    while count < limit and (k + count) * step < end:
        count += 1
    assert before(end, k, step, limit) == count


@given(
    table=st.lists(
        st.tuples(st.floats(-2.0, 5.0), st.floats(0.0, 0.5), st.floats(0.0, 3.0)),
        min_size=2,
        max_size=5,
    ),
    active=st.integers(0, 4),
    distance=st.one_of(st.just(math.inf), st.floats(0.0, 1.0)),
    failures=st.lists(st.integers(0, 3), min_size=5, max_size=5),
    delay=st.floats(0.0, 20.0),
    count=st.integers(1, 400),
    step=st.sampled_from([0.01, 0.02, 0.004]),
)
def test_a_clear_hold_has_no_switch_in_any_cycle(
    table, active, distance, failures, delay, count, step
):
    """When both ends clear the margin, no cycle in between would switch (cycle by cycle)."""
    from paci_cli.run.hold import _clear
    from paci_cli.run.segment import FAILURE_PENALTY, MIN_DISTANCE, SWITCH_MARGIN

    names = [f"c{i}" for i in range(len(table))]
    active_name = names[active % len(names)]
    rows = [(n, b, d, p) for n, (b, d, p) in zip(names, table, strict=True)]
    failed = {n: f for n, f in zip(names, failures, strict=False) if f}
    segment = SimpleNamespace(
        table=rows,
        active_name=active_name,
        failures=failed,
        sensed=distance,
        costs=dict.fromkeys(names, 0.0),
    )
    delays = [delay]
    for _ in range(count - 1):
        delays.append(delays[-1] + step)
    if not _clear(segment, delays[0], delays[-1]):
        return
    for d in delays:  # SegmentRun._evaluate and the cost part of _challenger, as written
        floor = MIN_DISTANCE if distance < MIN_DISTANCE else distance
        inverse = 0.0 if math.isinf(distance) else 1.0 / floor
        costs = {
            n: b + di * inverse + p * d + FAILURE_PENALTY * failed.get(n, 0) for n, b, di, p in rows
        }
        best = min(costs, key=costs.__getitem__)
        current = costs[active_name]
        assert best == active_name or costs[best] >= current - (SWITCH_MARGIN * abs(current) + 0.01)


# -- set-up made once per trace / robot --------------------------------------------------


def test_sensors_of_one_trace_share_its_tables_and_read_the_same():
    plan, robot = _part("transfer")
    trace = _trace(plan, robot, plan.segments[0].id, 0.5, 1.0, 2.0, 0.2, None, False)
    options = SensorOptions(seed=4)
    first, second = EmulatedSensor(trace, options), EmulatedSensor(trace, options)
    assert first._tracks is second._tracks
    times = [0.0, 0.55, 1.0, 1.37, 2.5, 4.0]
    for t in times:
        a, b = first.read(t), second.read(t)
        assert a.sample == b.sample and a.names == b.names
        assert np.array_equal(a.capsules.starts, b.capsules.starts)
    # rows added to the trace: a new sensor sees them
    part = next(iter(trace.parts.values()))
    part.times.append(part.times[-1] + 100.0)
    part.starts.append(part.starts[-1])
    part.ends.append(part.ends[-1])
    part.radii.append(part.radii[-1])
    assert EmulatedSensor(trace, options)._tracks is not first._tracks


def test_the_latency_model_needs_no_collision_world_for_a_measured_robot():
    from paci_cli.kin.collision import CollisionWorld, ObstacleShape
    from paci_cli.run.context import latency_model
    from paci_cli.run.latency import LatencyModel

    plan, robot = _part("transfer")
    static = [
        ObstacleShape(o.name, o.kind, tuple(o.dims), tuple(o.translation), tuple(o.quaternion))
        for o in plan.scene
    ]
    pairs = len(CollisionWorld(robot, static).geometry.collisionPairs)
    assert latency_model(robot, static) == LatencyModel.for_robot(robot.name, pairs)
