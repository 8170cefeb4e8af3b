"""Sweep statistics: every execution counted, intervals that suit positive durations."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.sweep.execution import failed_outcome, outcome
from paci_cli.sweep.results import summarize
from paci_cli.sweep.stats import MIN_COMPLETED, interval_seed, time_stats

durations = st.lists(
    st.floats(min_value=0.05, max_value=300.0, allow_nan=False), min_size=2, max_size=25
)


@settings(deadline=None, max_examples=60)  # no timing in tests; the first call imports scipy
@given(durations, st.integers(0, 2**31))
def test_the_interval_never_leaves_the_observed_times(times, seed):
    stats = time_stats(times, seed)
    assert 0 < min(times) - 1e-9 <= stats.low <= stats.high <= max(times) + 1e-9
    assert stats.few == (len(times) < MIN_COMPLETED)
    assert stats == time_stats(times, seed)  # seeded: the same rows, the same summary


def test_a_long_outlier_among_few_times_keeps_the_interval_above_zero():
    # A Student-t interval of these is (-12.3, 30.4) s: below zero seconds.
    stats = time_stats([4.0, 4.2, 19.0], interval_seed(0, 0))
    assert stats.low >= 4.0 and stats.high <= 19.0 and stats.few
    assert stats.mean == pytest.approx(9.0667, abs=1e-4)


def test_equal_times_give_that_time_and_one_time_gives_no_interval():
    assert time_stats([5.0, 5.0, 5.0], 1)[4:6] == (5.0, 5.0)
    one = time_stats([5.0], 1)
    assert math.isnan(one.low) and math.isnan(one.high) and one.few


def _row(point, repeat, status, time, stops=0):
    return {
        "point": str(point),
        "repeat": str(repeat),
        "d": "0.02",
        "status": status,
        "execution_time": str(time),
        "stops": str(stops),
        "first_stop_separation": "0.1" if stops else "nan",
        "stopped_time": "1.5" if stops else "0.0",
        "attempts": "2",
        "planning_time": "0.2",
        "detour_time": "3.0",
    }


def test_the_summary_counts_every_status_and_says_what_its_statistics_include():
    rows = [
        _row(0, 0, "completed", 10.0, stops=1),
        _row(0, 1, "failsafe", 3.0, stops=1),
        _row(0, 2, "timeout", 99.0),
        _row(0, 3, "completed", 12.0),
        _row(0, 4, "failed", "nan"),
        _row(0, 5, "stalled", 50.0),
    ]
    (point,) = summarize(rows, ["d"], 0, {0: {"t": 0.07, "t_minus_s_p": -1.0}})
    assert (point["executions"], point["completed"], point["failsafe"], point["other"]) == (
        6,
        2,
        1,
        3,
    )
    assert point["stats_over"] == "completed" and point["mean_time"] == 11.0
    assert point["few"] is True and point["stopped"] == 1
    assert point["mean_first_stop_separation"] == 0.1  # the execution that stopped
    assert point["mean_stopped_time"] == 0.75 and point["t_minus_s_p"] == -1.0
    assert list(point)[:3] == ["point", "d", "t"]


def test_a_point_without_a_completed_execution_has_no_statistics():
    (point,) = summarize([_row(0, 0, "failsafe", 3.0)], ["d"], 0, {})
    assert point["completed"] == 0 and point["failsafe"] == 1
    assert math.isnan(point["mean_time"]) and math.isnan(point["ci95_low"])


SUMMARY = {
    "reason": "",
    "segments": [
        {
            "duration": 7.5,
            "min_separation": 0.04,
            "stops": 2,
            "stopped_time": 3.25,
            "switches": [{"time": 1.0}],
            "replans": 1,
            "reconnects": 0,
            "failed_plans": 1,
        }
    ],
}
EVENTS = [
    {"time": 0.0, "type": "segment_start"},
    {"time": 1.2, "type": "stop", "distance": 0.081},
    {"time": 3.0, "type": "reconnect", "ok": False, "latency": 0.1, "validity_checks": 40},
    {
        "time": 3.5,
        "type": "replan",
        "ok": True,
        "duration": 4.25,
        "latency": 0.25,
        "validity_checks": 900,
    },
    {"time": 5.0, "type": "stop", "distance": 0.05},
]


def test_a_row_reports_the_mechanism_from_the_run_summary_and_events():
    row = outcome("completed", SUMMARY, EVENTS)
    assert row["first_stop_time"] == 1.2 and row["first_stop_separation"] == 0.081
    assert (row["attempts"], row["replans"], row["failed_plans"]) == (2, 1, 1)
    assert row["detour_time"] == 4.25 and row["stopped_time"] == 3.25
    assert (row["planning_time"], row["validity_checks"]) == (0.35, 940)
    assert (row["stops"], row["switches"], row["execution_time"]) == (2, 1, 7.5)


def test_an_internal_error_is_a_failed_execution_not_a_fail_safe():
    summary = {**SUMMARY, "reason": "internal error: KeyError: 'x'"}
    assert outcome("failsafe", summary, [])["status"] == "failed"
    assert outcome("failsafe", {**SUMMARY, "reason": "separation 0.01 m"}, [])["status"] == (
        "failsafe"
    )
    broken = failed_outcome("RuntimeError: boom")
    assert broken["status"] == "failed" and math.isnan(broken["execution_time"])
