"""paci send-edo against the e.DO emulator: the documented ack sequences and what goes wrong."""

from __future__ import annotations

import json

import pytest

from paci_cli.api import send_to_edo
from paci_cli.backends.edo import EdoError, EdoOptions
from paci_cli.errors import PlanFileError
from paci_cli.plan.io import write_plan
from tests.edo.emulator import Emulator
from tests.run.helpers import example_plan, example_plan_file

FAST = EdoOptions(received_timeout=0.5, executed_margin=1.0, state_timeout=2.0)


@pytest.fixture(scope="module")
def plan_file():
    return example_plan_file()


def _send(plan_file, emulator, **kw):
    port = emulator.start()
    try:
        return send_to_edo(
            plan_file, "127.0.0.1", port, segments=kw.pop("segments", "1..4"), options=FAST, **kw
        )
    finally:
        emulator.stop()


def test_a_calibrated_robot_receives_every_command_with_valid_fields(plan_file):
    emulator = Emulator()
    sent = _send(plan_file, emulator, segments="1..5", resolution=3)
    assert sent == 3 + 3 + 1 + 3 + 3
    assert emulator.problems == []
    arm = [m for m in emulator.moves if m["target"]["joints_mask"] == 63]
    gripper = [m for m in emulator.moves if m["target"]["joints_mask"] == 64]
    assert len(arm) == 12 and len(gripper) == 1
    assert gripper[0]["target"]["joints_data"] == [0.0] * 6 + [28.0]  # mm
    assert [m["delay"] for m in arm[:3]] == [255, 255, 0]  # blended, then stop at the target
    # degrees on the wire: the last target of segment 5 is its plan end in degrees
    plan, _ = example_plan()
    import math

    end = [math.degrees(v) for v in plan.segments[4].trajectory.q[-1]]
    assert arm[-1]["target"]["joints_data"] == pytest.approx(end, abs=1e-3)


def test_an_uncalibrated_robot_times_out_and_gets_nothing_more(plan_file):
    emulator = Emulator(state=1)
    with pytest.raises(EdoError) as err:
        _send(plan_file, emulator)
    assert "not calibrated" in err.value.diagnostics[0].message
    assert emulator.moves == []


def test_moves_ignored_without_an_ack_time_out(plan_file):
    emulator = Emulator(brake_after=2)
    with pytest.raises(EdoError) as err:
        _send(plan_file, emulator)
    assert (
        "BRAKED" in err.value.diagnostics[0].message
        or "no acknowledgement" in err.value.diagnostics[0].message
    )
    assert len(emulator.moves) == 3


@pytest.mark.parametrize(
    ("flags", "text"),
    [
        ({"reject": True}, "was rejected"),
        ({"buffer_full_after": 1}, "buffer full"),
        ({"error_code": -51}, "joint out of range"),
    ],
)
def test_refusals_and_errors_end_the_stream(plan_file, flags, text):
    emulator = Emulator(**flags)
    with pytest.raises(EdoError) as err:
        _send(plan_file, emulator)
    assert text in err.value.diagnostics[0].message
    cancels = [
        f
        for f in emulator.received
        if f.get("op") == "publish" and f["msg"].get("move_command") == 67
    ]
    assert cancels, "a failed stream sends a cancel"


def test_pause_and_resume_replies_are_not_completions(plan_file):
    emulator = Emulator(pause_replies=True)
    assert _send(plan_file, emulator, segments="1", resolution=4) == 4
    assert len(emulator.moves) == 4


@pytest.mark.slow
def test_a_dropped_connection_stops_without_replaying_motion(plan_file):
    import time

    emulator = Emulator(drop_after=2)
    port = emulator.start()
    try:
        with pytest.raises(EdoError) as err:
            send_to_edo(plan_file, "127.0.0.1", port, segments="1..4", options=FAST)
        assert (
            "lost" in err.value.diagnostics[0].message
            or "no acknowledgement" in err.value.diagnostics[0].message
        )
        # roslibpy reconnects after 1 s by default and replays queued sends: watch past that
        time.sleep(1.6)  # an observation window for an event that must not happen
        assert emulator.connections == 1
        assert len(emulator.moves) == 3  # the third arrived; nothing was sent again
    finally:
        emulator.stop()


def test_ctrl_c_sends_a_cancel(plan_file):
    emulator = Emulator()

    def interrupt(done, total, step):
        if done == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        _send(plan_file, emulator, on_step=interrupt)
    assert emulator.received[-1]["msg"]["move_command"] == 67


def test_dry_run_records_are_byte_identical_and_within_limits(plan_file, tmp_path):
    for name in ("a.jsonl", "b.jsonl"):
        send_to_edo(plan_file, None, dry_run=True, record=tmp_path / name)
    a, b = (tmp_path / "a.jsonl").read_bytes(), (tmp_path / "b.jsonl").read_bytes()
    assert a == b
    frames = [json.loads(line) for line in a.decode().splitlines()]
    moves = [f["msg"] for f in frames if f["dir"] == "out" and f.get("op") == "publish"]
    plan, _ = example_plan()
    import math

    for m in moves:
        data = m["target"]["joints_data"]
        if m["target"]["joints_mask"] == 63:
            for value, lo, hi in zip(
                data, plan.robot.limits.lower, plan.robot.limits.upper, strict=False
            ):
                assert math.degrees(lo) <= value <= math.degrees(hi)
        else:
            assert 0.0 <= data[6] <= 80.0


def test_targets_beyond_the_limits_are_refused_before_anything_is_sent(plan_file, tmp_path):
    plan, _ = example_plan()
    bad = plan.model_copy(deep=True)
    bad.segments[0].trajectory.q[-1][1] = 2.0  # 114.6 deg on joint 2
    write_plan(bad, tmp_path / "bad.json")
    emulator = Emulator()
    with pytest.raises(PlanFileError) as err:  # a plan beyond the limits is refused when read
        _send(tmp_path / "bad.json", emulator)
    assert "joint 2 = 2.0000 rad is outside its limits" in err.value.diagnostics[0].message
    assert emulator.received == []


def test_init_walks_the_machine_states_in_order():
    from paci_cli.backends.edo import EdoClient, Recorder, RoslibpyTransport

    emulator = Emulator(state=0)
    port = emulator.start()
    try:
        client = EdoClient(RoslibpyTransport("127.0.0.1", port, Recorder(None)), FAST)
        client.initialise(timeout=5.0)
        client.close()
    finally:
        emulator.stop()
    topics = [f["topic"] for f in emulator.received if f.get("op") == "publish"]
    assert topics == ["/bridge_init", "/bridge_jnt_reset", "/bridge_jnt_calib"]
    init = next(
        f["msg"]
        for f in emulator.received
        if f.get("topic") == "/bridge_init" and f.get("op") == "publish"
    )
    assert init == {"mode": 0, "joints_mask": 127, "reduction_factor": 0.0}
    assert emulator.state == 2


def test_the_heartbeat_is_armed_beaten_and_disarmed(plan_file):
    emulator = Emulator(move_time=0.05)
    _send(plan_file, emulator, segments="1..2", heartbeat=True)
    beats = [
        f
        for f in emulator.received
        if f.get("op") == "publish" and f["topic"].startswith("/tablet_HB")
    ]
    assert beats[0]["topic"] == "/tablet_HB_start" and beats[0]["msg"] == {"data": True}
    assert beats[-1]["topic"] == "/tablet_HB_start" and beats[-1]["msg"] == {"data": False}
    assert any(b["topic"] == "/tablet_HB" for b in beats)
