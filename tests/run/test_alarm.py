"""The alarm follows the separation (docs/online.md), checked from what a run records."""

from __future__ import annotations

import csv

import numpy as np

from paci_cli.human.sensor import EmulatedSensor, SensorOptions
from paci_cli.human.synth import nominal_timeline
from paci_cli.human.trace import load_trace, write_trace
from paci_cli.run.loop import RunOptions, run_plan
from paci_cli.run.recorder import RunRecorder
from tests.run.helpers import RecordingBackend


class AlarmBackend(RecordingBackend):
    """Keeps every switch of the alarm."""

    def __init__(self):
        super().__init__()
        self.alarm: list[bool] = []

    def alert(self, on, message):
        super().alert(on, message)
        self.alarm.append(on)


def hand_near(plan, robot, tmp_path, segment_ids, offset, name, approach=None):
    """A hand near C during the given segments, away otherwise.

    ``offset`` [m] from C, or with ``approach`` = (from [m], to [m], over [s]) the hand moves
    radially (away from the base) from ``from`` to ``to`` beyond C at ``offset``'s height.
    """
    ids = [s.id for s in plan.segments]
    end_of = next(s for s in plan.segments if s.id == "descend-C")
    c = robot.tool_pose(np.array(end_of.trajectory.q[-1])).translation
    radial = np.array([c[0], c[1], 0.0]) / np.hypot(c[0], c[1])
    timeline = nominal_timeline(plan, 2.0)
    begin = timeline[ids.index(segment_ids[0])][0]
    end = timeline[ids.index(segment_ids[-1])][1]
    away = (2.0, 2.0, 0.0, 2.2, 2.0, 0.0)

    def pose(t):
        if approach is None:
            hand = c + np.array(offset)
            return (*hand, *(hand + np.array([0.25, 0.0, 0.0])))
        start, stop, over = approach
        out = start + (stop - start) * min(1.0, max(0.0, (t - begin) / over))
        hand = c + out * radial + np.array([0.0, 0.0, offset[2]])
        return (*hand, *(hand + 0.25 * radial))

    window = end + (3.0 if approach is not None else 0.0)
    rows = [
        (k / 10, "hand", pose(k / 10) if begin <= k / 10 <= window else away, 0.045, "")
        for k in range(0, 700)
    ]
    write_trace(tmp_path / f"{name}.csv", rows)
    trace = load_trace(tmp_path / f"{name}.csv")
    backend = AlarmBackend()
    out = tmp_path / name
    result = run_plan(
        plan,
        robot,
        EmulatedSensor(trace, SensorOptions(noise=0.0)),
        [],
        [],
        backend,
        RunOptions(confirm_after=2.0),
        RunRecorder(out, robot.joint_names),
    )
    with (out / "telemetry.csv").open() as f:
        telemetry = list(csv.DictReader(f))
    return result, backend, telemetry


def test_the_alarm_does_not_toggle_between_armed_segments(plan_a, robot_a, tmp_path):
    # the hand stays ~0.15–0.25 m away across three alert-armed segments
    result, backend, _ = hand_near(
        plan_a, robot_a, tmp_path, ["descend-C", "release-C", "retreat-C"], (0.05, 0.2, 0.0), "near"
    )
    assert result.status == "completed"
    alerts = [e for e in result.events if e["type"] == "alert"]
    on = [e for e in alerts if e["on"]]
    assert len(on) == 1, [(e["time"], e["segment"], e["on"]) for e in alerts]
    assert backend.alarm[0] is True


def test_a_non_restrictive_stop_keeps_the_alarm_on_and_resumes_beyond_t(plan_a, robot_a, tmp_path):
    # during the retreat the hand comes from 0.5 m to 0.15 m beyond C, stays 3 s, leaves
    result, _, telemetry = hand_near(
        plan_a, robot_a, tmp_path, ["retreat-C"], (0, 0, 0.15), "close", (0.5, 0.15, 0.6)
    )
    assert result.status == "completed"
    retreat = next(s for s in result.summary.segments if s.id == "retreat-C")
    assert retreat.stops >= 1
    rows = [r for r in telemetry if r["segment"] == "retreat-C"]
    sep = np.array([float(r["separation"]) for r in rows])
    rate = np.array([float(r["rate"]) for r in rows])
    # the alarm sounds through the stop: it goes off only once the hand is beyond the alert
    # distance, never because the robot stopped or stop and go took over
    alert = next(s for s in plan_a.segments if s.id == "retreat-C").behavior.alert_distance
    by_time = {round(float(r["time"]), 2): s for r, s in zip(rows, sep, strict=True)}
    offs = [e for e in result.events if e["type"] == "alert" and not e["on"]]
    assert all(e["distance"] is None or e["distance"] > alert for e in offs)
    held = rate == 0.0
    assert held.any()
    first_held = round(float(rows[int(np.argmax(held))]["time"]), 2)
    ons = [e["time"] for e in result.events if e["type"] == "alert" and e["on"]]
    assert ons and min(ons) <= first_held and by_time[first_held] <= alert
    # it never moves inside the stop distance once stopped: a resume comes beyond t
    stopped = np.flatnonzero(rate == 0.0)
    resumed = [k for k in range(stopped[0], len(rate)) if rate[k] > 0 and rate[k - 1] == 0]
    for k in resumed:
        assert sep[k - 1] > retreat.reaction_distance
