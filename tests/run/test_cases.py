"""The paper's three interaction cases (DESIGN §8): the shapes of its results must hold."""

from __future__ import annotations

import numpy as np
import pytest

from paci_cli.human.synth import Obstruction
from paci_cli.run.loop import RunOptions
from tests.run.helpers import run_case, segment, segments

SEG5 = "transfer-A-C"
SHORT = Obstruction(SEG5, at=0.5, start=0.5, duration=2.5)
LONG = Obstruction(SEG5, at=0.5, start=0.5, duration=15.0)


@pytest.fixture(scope="module")
def cases(plan_a, robot_a, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("cases")
    return {
        1: run_case(plan_a, robot_a, tmp, None, name="c1.csv")[0],
        2: run_case(plan_a, robot_a, tmp, SHORT, name="c2.csv")[0],
        3: run_case(plan_a, robot_a, tmp, LONG, name="c3.csv")[0],
        "3-wait": run_case(
            plan_a,
            robot_a,
            tmp,
            LONG,
            RunOptions(confirm_after=2.0, behaviors={SEG5: "unlimited_time_stop"}),
            name="c3w.csv",
        )[0],
    }


def test_case_1_never_stops(cases):
    result = cases[1]
    assert result.status == "completed"
    assert all(s["stops"] == 0 and not s["switches"] for s in segments(result))
    assert segment(result, SEG5)["duration"] == pytest.approx(
        segment(result, SEG5)["nominal_duration"], abs=0.02
    )


def test_case_2_waits_and_stop_and_go_stays_cheapest(cases):
    two, one = segment(cases[2], SEG5), segment(cases[1], SEG5)
    assert two["stops"] >= 1
    assert two["switches"] == [] and two["controllers_used"] == ["stop_and_go"]
    assert two["duration"] > one["duration"] + 1.0


def test_case_3_goes_around_and_beats_waiting(cases):
    three, wait = segment(cases[3], SEG5), segment(cases["3-wait"], SEG5)
    assert [w["from"] for w in three["switches"]] == ["stop_and_go"]
    assert three["switches"][0]["to"] in ("reconnect", "replan")
    assert three["reconnects"] + three["replans"] >= 1
    assert three["duration"] < wait["duration"]
    assert wait["controllers_used"] == ["stop_and_go"]


def test_the_three_cases_agree_before_segment_5_and_run_parallel_after(cases):
    ends = {k: [s["end"] for s in segments(cases[k])] for k in (1, 2, 3)}
    index = [s["id"] for s in segments(cases[1])].index(SEG5)
    for k in (2, 3):
        assert ends[k][:index] == ends[1][:index]
        shift = ends[k][index] - ends[1][index]
        assert shift > 0
        assert np.allclose(np.array(ends[k][index:]) - np.array(ends[1][index:]), shift, atol=0.05)


def test_restrictive_segments_never_change_their_trajectory(plan_a, robot_a, tmp_path):
    # a forearm rests 12 cm beside C during the restrictive descent: alert only, path kept
    c = robot_a.tool_pose(
        np.array(next(s for s in plan_a.segments if s.id == "descend-C").trajectory.q[-1])
    ).translation
    hand = (c[0] + 0.05, c[1] + 0.13, c[2])
    elbow = (c[0] + 0.30, c[1] + 0.13, c[2])
    from paci_cli.human.synth import nominal_timeline

    ids = [s.id for s in plan_a.segments]
    begin, end = nominal_timeline(plan_a, 2.0)[ids.index("descend-C")]
    away = (2.0, 2.0, 0.0, 2.2, 2.0, 0.0)
    extra = [
        (k / 10, "hand", (*hand, *elbow) if begin <= k / 10 <= end else away, 0.045, "")
        for k in range(0, 600)
    ]
    result, backend = run_case(plan_a, robot_a, tmp_path, None, extra_rows=extra)
    assert result.status == "completed"
    descend = segment(result, "descend-C")
    assert descend["stops"] == 0 and descend["switches"] == []
    assert descend["alerts"] >= 1
    ref = next(s for s in plan_a.segments if s.id == "descend-C")
    start = round(descend["start"] * 100)
    commanded = np.array([q for q, _ in backend.log[start : start + len(ref.trajectory.q) - 1]])
    assert np.allclose(commanded, np.array(ref.trajectory.q)[1:], atol=1e-12)
