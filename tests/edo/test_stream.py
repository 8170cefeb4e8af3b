"""The command stream of a plan or a run: waypoint spacing, chords near the path, timing."""

from __future__ import annotations

import math

import numpy as np
import pytest

from paci_cli.edo.steps import Sampling, Step, from_plan, from_run, select
from paci_cli.edo.stream import plan_overrides, stretch_override
from paci_cli.human.synth import Obstruction
from paci_cli.run.loop import RunOptions
from tests.edo.conftest import segment_plan_file
from tests.run.helpers import example_plan

LIMITS = (22.8, 22.8, 22.8, 33.6, 33.6, 33.6)


def _tool(robot):
    def position(q):
        return tuple(robot.tool_pose(np.asarray(q, dtype=float)).translation)

    return position


def test_plan_waypoints_are_at_most_a_quarter_second_apart_and_start_with_the_gripper():
    plan, robot = example_plan()
    steps = from_plan(plan, select(plan, None), Sampling(resolution=2, tool=_tool(robot)))
    assert steps[0].kind == "gripper" and steps[0].width_mm == 80.0
    moves = [s for s in steps if s.kind == "move"]
    assert moves and max(s.duration for s in moves) <= 0.25 + 1e-9
    # each motion ends exactly at its planned end, stopping there
    ends = [s for s in steps if s.kind == "move" and not s.fly]
    motions = [s for s in plan.segments if s.tool is None]
    assert len(ends) == len(motions)
    for step, seg in zip(ends, motions, strict=True):
        assert step.joints_deg == pytest.approx(
            [math.degrees(v) for v in seg.trajectory.q[-1]], abs=1e-3
        )


def test_a_runs_detour_is_streamed_within_5_mm_of_the_path_the_controller_chose(tmp_path):
    from paci_cli.api import read_plan, robot_for_plan, run_plan_files, synthesize_trace

    plan_file = segment_plan_file("transfer-A-C")
    synthesize_trace(
        plan_file, tmp_path / "t.csv", Obstruction("transfer-A-C", at=0.5, start=0.5, duration=15.0)
    )
    result = run_plan_files(plan_file, tmp_path / "t.csv", tmp_path / "run", RunOptions())
    seg = result.summary.segments[0]
    assert seg.reconnects + seg.replans >= 1  # there is a detour to stream
    plan = read_plan(plan_file)
    robot = robot_for_plan(plan, "plan")
    tool = _tool(robot)
    steps = from_run(tmp_path / "run", plan, select(plan, None), Sampling(tool=tool))
    import csv

    rows = list(csv.DictReader((tmp_path / "run" / "telemetry.csv").open()))
    path = np.array([tool([float(r[f"q{i}"]) for i in range(1, 7)]) for r in rows])
    targets = [np.radians(s.joints_deg) for s in steps if s.kind == "move"]
    start = np.array(plan.robot.home)
    worst = 0.0
    for a, b in zip([start, *targets[:-1]], targets, strict=True):
        for s in np.linspace(0.0, 1.0, 9):
            chord = np.array(tool(a + s * (b - a)))
            worst = max(worst, float(np.min(np.linalg.norm(path - chord, axis=1))))
    assert worst <= 0.005 + 0.001  # 5 mm, plus the path's own sampling (10 ms of motion)
    assert max(s.duration for s in steps if s.kind == "move") <= 0.25 + 1e-9


def test_an_override_carries_a_stretchs_planned_time():
    one = [[22.8, 0, 0, 0, 0, 0]]  # one second at full speed on joint 1
    assert stretch_override(one, 1.5, LIMITS, 100) == 100  # (L + 0.5 s) / T
    assert stretch_override(one, 3.0, LIMITS, 100) == 50  # planned at half speed
    assert stretch_override(one, 1.5, LIMITS, 50) == 50  # --speed 50
    assert stretch_override(one, 0.1, LIMITS, 100) == 100  # never above 100 %


def test_each_stretch_gets_its_own_override():
    steps = [
        Step("move", "a", (22.8, 0, 0, 0, 0, 0), 1.0, fly=True),
        Step("move", "a", (45.6, 0, 0, 0, 0, 0), 1.0, fly=False),
        Step("gripper", "b", width_mm=30.0),
        Step("move", "c", (45.6, 22.8, 0, 0, 0, 0), 3.0, fly=False),
    ]
    overrides = plan_overrides(steps, LIMITS, 100)
    assert overrides[0] == overrides[1] > overrides[3]
    assert overrides[2] == 100  # a gripper move runs at --speed


def _planar(q):
    """A planar two-link arm's tip [m] (links 0.3 m and 0.25 m): a cheap stand-in tool."""
    a, b = q[0], q[0] + q[1]
    return (0.3 * math.cos(a) + 0.25 * math.cos(b), 0.3 * math.sin(a) + 0.25 * math.sin(b), 0.0)


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.floats(-2.0, 2.0), min_size=4, max_size=4),
    st.integers(20, 400),
    st.integers(1, 8),
    st.floats(0.05, 0.5),
)
def test_waypoints_keep_their_spacing_and_their_chords_near_the_path(coeffs, n, resolution, gap):
    from paci_cli.edo.steps import _waypoints

    t = [k * 0.01 for k in range(n)]
    # a smooth joint path: a cubic in time per joint
    q = [[coeffs[0] * s + coeffs[1] * s**3, coeffs[2] * s**2 + coeffs[3] * s, s] for s in t]
    sampling = Sampling(resolution=resolution, max_gap=gap, tolerance=0.005, tool=_planar)
    points = _waypoints(q, t, sampling)
    assert points[-1][0] == q[-1]
    assert all(dt <= gap + 1e-9 for _, dt in points)
    picks = [q.index(p) for p, _ in points]
    assert picks == sorted(set(picks))
    for a, b in zip([0, *picks[:-1]], picks, strict=True):
        for k in range(a, b + 1):
            s = (k - a) / (b - a) if b > a else 0.0
            chord = _planar([x + s * (y - x) for x, y in zip(q[a], q[b], strict=True)])
            assert math.dist(chord, _planar(q[k])) <= 0.005 + 1e-9
