"""Synthetic traces: an approaching forearm moves at its speed from its distance onto the path."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.human.synth import ROW_SPACING, Obstruction, Operator, nominal_timeline, synthesize
from tests.run.helpers import example_plan

SEGMENT = "transfer-A-C"


def _forearm(rows):
    return [(t, np.array(c[:3]), np.array(c[3:])) for t, part, c, _, _ in rows if part == "forearm"]


def _path_point(plan, robot, at):
    ref = next(s for s in plan.segments if s.id == SEGMENT)
    q = np.array(ref.trajectory.q)
    i = int(np.clip(round(at * (len(q) - 1)), 1, len(q) - 2))
    return robot.tool_pose(q[i]).translation


def _gap(point, hand, elbow, radius):
    """Distance from the path point to the forearm capsule's surface [m]."""
    axis = elbow - hand
    s = np.clip(np.dot(point - hand, axis) / np.dot(axis, axis), 0.0, 1.0)
    return float(np.linalg.norm(point - (hand + s * axis))) - radius


@settings(deadline=None, max_examples=12)
@given(
    speed=st.floats(0.05, 2.0),
    distance=st.floats(0.0, 0.6),
    start=st.floats(0.5, 3.0),
    at=st.floats(0.2, 0.8),
)
def test_an_approaching_forearm_starts_at_its_distance_and_moves_at_its_speed(
    speed, distance, start, at
):
    plan, robot = example_plan()
    operator = Operator()
    obstruction = Obstruction(
        SEGMENT, at=at, start=start, duration=2.0, speed=speed, distance=distance
    )
    rows = synthesize(plan, robot, obstruction)
    arm = _forearm(rows)
    begin = dict(zip([s.id for s in plan.segments], nominal_timeline(plan, 2.0), strict=True))
    arrive = begin[SEGMENT][0] + start
    glide = obstruction.approach_time(operator)
    assert glide == pytest.approx((distance + operator.forearm_radius + 0.13) / speed)
    point = _path_point(plan, robot, at)
    during = [(t, h, e) for t, h, e in arm if arrive - glide - 1e-9 <= t <= arrive + 1e-9]
    t0, h0, e0 = during[0]
    assert t0 == pytest.approx(arrive - glide, abs=1e-6)
    assert _gap(point, h0, e0, operator.forearm_radius) == pytest.approx(distance, abs=1e-6)
    for (ta, ha, ea), (tb, hb, eb) in itertools.pairwise(during):
        step = np.linalg.norm(hb - ha)
        assert step <= ROW_SPACING + 1e-9  # a row every centimetre of travel
        assert step == pytest.approx(speed * (tb - ta), abs=1e-6)
        assert np.allclose(hb - ha, eb - ea)  # a translation along its own axis
        assert _gap(point, hb, eb, 0.0) <= _gap(point, ha, ea, 0.0) + 1e-9  # always nearer
    _, h_end, e_end = during[-1]
    assert _gap(point, h_end, e_end, operator.forearm_radius) < 0  # across the path


def test_without_a_speed_the_forearm_blends_in_as_before():
    plan, robot = example_plan()
    blend = synthesize(plan, robot, Obstruction(SEGMENT, at=0.5, start=0.5, duration=2.0))
    times = [t for t, part, *_ in blend if part == "forearm"]
    assert np.allclose(np.diff(times), 0.1)  # the trace rate only


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        ({"speed": 0.0}, "speed=0 m/s must be > 0"),
        ({"distance": -0.1}, "distance=-0.1 m must be within 0..2"),
        ({"at": 1.5}, "at=1.5 must be within 0..1"),
        ({"approach": 0.0}, "approach=0 s must be > 0"),
    ],
)
def test_bad_obstructions_are_refused_when_built(fields, message):
    with pytest.raises(ValueError, match=message):
        Obstruction(SEGMENT, **fields)


def test_paci_trace_writes_an_approach_and_refuses_a_speed_without_a_segment(tmp_path):
    from typer.testing import CliRunner

    from paci_cli.cli.app import app
    from paci_cli.human.trace import load_trace
    from tests.run.helpers import example_plan_file

    plan = str(example_plan_file())
    out = tmp_path / "approach.csv"
    runner = CliRunner()
    args = ["trace", plan, "-o", str(out), "--segment", SEGMENT, "--start", "1"]
    done = runner.invoke(app, [*args, "--speed", "0.2", "--distance", "0.3"])
    assert done.exit_code == 0, done.output
    plan_obj, robot = example_plan()
    expected = synthesize(plan_obj, robot, Obstruction(SEGMENT, start=1.0, speed=0.2, distance=0.3))
    assert len(load_trace(out).parts["forearm"].times) == len(
        [r for r in expected if r[1] == "forearm"]
    )
    refused = runner.invoke(app, ["trace", plan, "-o", str(tmp_path / "x.csv"), "--speed", "1"])
    assert refused.exit_code == 1 and not (tmp_path / "x.csv").exists()
    assert "--speed needs --segment" in refused.output
