"""``paci send-edo`` against the emulated e.DO: pyedo's frames, acks, init, failures."""

from __future__ import annotations

import json
import math

import pytest
from typer.testing import CliRunner

from paci_cli.api import send_to_edo
from paci_cli.cli.app import app
from paci_cli.edo import protocol as p
from paci_cli.edo.client import EdoOptions
from paci_cli.edo.protocol import EdoError
from paci_cli.edo.schema import MOVEMENT_COMMAND, PAYLOAD, check_fields
from paci_cli.errors import PlanFileError
from paci_cli.plan.io import write_plan
from tests.run.helpers import example_plan, example_plan_file

FAST = EdoOptions(received_timeout=1.0, executed_margin=3.0, state_timeout=2.0, init_timeout=10.0)
runner = CliRunner()


@pytest.fixture(scope="module")
def plan_file():
    return example_plan_file()


def _send(plan_file, em, **kw):
    try:
        return send_to_edo(
            plan_file, "127.0.0.1", em.port, segments=kw.pop("segments", "1"), options=FAST, **kw
        )
    finally:
        assert em.wait_until(lambda: not em.sockets)  # every frame sent has arrived


def _publishes(em, topic):
    return [f["msg"] for f in em.received if f.get("op") == "publish" and f["topic"] == topic]


def test_a_calibrated_robot_gets_pyedo_fields_only_and_ends_idle_at_the_target(plan_file, emulator):
    em = emulator(payload_field=False)  # firmware before edo_core_msgs 3.1.2: no payload
    sent = _send(plan_file, em, resolution=3)
    assert em.problems == []
    assert all(set(m) == set(MOVEMENT_COMMAND) for m in em.moves)
    gripper, *arm = em.moves
    assert gripper["target"] == {**gripper["target"], "joints_mask": 64}
    assert gripper["target"]["joints_data"] == [0.0] * 6 + [80.0]  # the plan's starting width
    assert sent == len(em.moves)
    assert [m["delay"] for m in arm] == [255] * (len(arm) - 1) + [0]
    plan, _ = example_plan()
    end = [math.degrees(v) for v in plan.segments[0].trajectory.q[-1]]
    assert arm[-1]["target"]["joints_data"] == pytest.approx(end, abs=1e-3)
    assert em.queue == deque_empty() and em.state == p.CALIBRATED  # nothing still running
    assert em.joints[:6] == pytest.approx(end, abs=1e-3)


def deque_empty():
    from collections import deque

    return deque()


def test_stray_duplicate_and_late_acks_complete_nothing(plan_file, emulator):
    strays = {2: [(2, 20), (2, 1), (2, 0), (1, 12), (2, 40), (2, 50)], 3: [(2, 11)]}
    em = emulator(extra_acks=strays)
    sent = _send(plan_file, em, resolution=3)
    assert sent == len(em.moves)
    plan, _ = example_plan()
    end = [math.degrees(v) for v in plan.segments[0].trajectory.q[-1]]
    # "sent" only once the robot stood idle at the last target, despite the duplicate {2, 11}
    assert em.state == p.CALIBRATED and not em.queue
    assert em.joints[:6] == pytest.approx(end, abs=1e-3)


def test_an_uncalibrated_robot_gets_nothing_and_a_hint(plan_file, emulator):
    em = emulator(state=p.NOT_CALIBRATED, opcode=p.JOINT_UNCALIBRATED)
    with pytest.raises(EdoError) as err:
        _send(plan_file, em)
    assert "NOT_CALIBRATED" in err.value.diagnostics[0].message
    assert "--init" in err.value.diagnostics[0].hint
    assert em.moves == []


def test_brakes_mid_stream_end_it(plan_file, emulator):
    em = emulator(brake_after=2)
    with pytest.raises(EdoError) as err:
        _send(plan_file, em)
    assert "BRAKED" in err.value.diagnostics[0].message
    assert len(em.moves) == 3


@pytest.mark.parametrize(
    ("flags", "text"),
    [
        ({"reject": True}, "rejected"),
        ({"buffer_full_after": 1}, "buffer"),
        ({"error_code": -51}, "joint out of range"),
    ],
)
def test_refusals_and_errors_end_the_stream_with_a_cancel(plan_file, emulator, flags, text):
    em = emulator(**flags)
    with pytest.raises(EdoError) as err:
        _send(plan_file, em)
    assert text in err.value.diagnostics[0].message
    assert _publishes(em, "/bridge_move")[-1]["move_command"] == p.CANCEL


def test_a_dropped_connection_ends_the_stream_and_is_not_reopened(plan_file, emulator):
    em = emulator(drop_after=2)
    with pytest.raises(EdoError) as err:
        _send(plan_file, em)
    assert "lost" in err.value.diagnostics[0].message
    assert em.connections == 1 and len(em.moves) == 3


def test_ctrl_c_sends_a_cancel(plan_file, emulator):
    em = emulator()

    def interrupt(done, total, step):
        if done == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        _send(plan_file, em, on_step=interrupt)
    assert _publishes(em, "/bridge_move")[-1]["move_command"] == p.CANCEL


def test_the_heartbeat_is_armed_beaten_and_disarmed(plan_file, emulator):
    em = emulator()
    _send(plan_file, em, heartbeat=True)
    beats = [
        f for f in em.received if f.get("op") == "publish" and f["topic"].startswith("/tablet_HB")
    ]
    arming = [b["msg"] for b in beats if b["topic"] == "/tablet_HB_start"]
    assert beats[0]["topic"] == "/tablet_HB_start"
    assert arming == [{"data": True}, {"data": False}]
    assert any(b["topic"] == "/tablet_HB" for b in beats)
    assert em.state == p.CALIBRATED  # never braked: the beats came in time


def test_a_slow_speed_streams_a_segment_whole(plan_file, emulator):
    plan, _ = example_plan()
    start = [math.degrees(v) for v in plan.segments[1].trajectory.q[0]] + [80.0]
    em = emulator(joints=start)
    sent = _send(plan_file, em, segments="2", speed=30)
    end = [math.degrees(v) for v in plan.segments[1].trajectory.q[-1]]
    assert em.state == p.CALIBRATED and em.joints[:6] == pytest.approx(end, abs=1e-3)
    # the first waypoint is ahead of the path's start: the robot is brought there first
    approach, *arm = [m for m in em.moves if m["target"]["joints_mask"] == 63]
    assert sent == len(arm) + 1  # the arm's waypoints and the starting gripper width
    assert approach["ovr"] == 30 and approach["delay"] == 0
    assert all(m["ovr"] == arm[0]["ovr"] for m in arm)  # one override per stretch


def test_dry_run_records_are_byte_identical_without_payload(plan_file, tmp_path):
    for name in ("a.jsonl", "b.jsonl"):
        send_to_edo(plan_file, None, dry_run=True, record=tmp_path / name)
    a, b = (tmp_path / "a.jsonl").read_bytes(), (tmp_path / "b.jsonl").read_bytes()
    assert a == b
    frames = [json.loads(line) for line in a.decode().splitlines()]
    moves = [f["msg"] for f in frames if f["dir"] == "out" and f.get("op") == "publish"]
    assert all("payload" not in m and not check_fields(m, MOVEMENT_COMMAND) for m in moves)
    plan, _ = example_plan()
    for m in moves:
        data = m["target"]["joints_data"]
        if m["target"]["joints_mask"] == 63:
            for value, lo, hi in zip(
                data, plan.robot.limits.lower, plan.robot.limits.upper, strict=True
            ):
                assert math.degrees(lo) <= value <= math.degrees(hi)
        else:
            assert 0.0 <= data[6] <= 80.0


def test_rosbridge_checks_refuse_unknown_fields_and_accept_missing_ones():
    full = p.movement_command(p.MOVE, [0.0] * 6)
    assert check_fields(full, MOVEMENT_COMMAND) == []
    old = {**full, "payload": dict.fromkeys(PAYLOAD, 0.0)}
    assert check_fields(old, MOVEMENT_COMMAND) == ["payload: no such field"]
    assert check_fields(old, MOVEMENT_COMMAND | {"payload": PAYLOAD}) == []
    assert check_fields({"move_command": 67}, MOVEMENT_COMMAND) == []
    assert check_fields({**full, "ovr": 1.5}, MOVEMENT_COMMAND) == ["ovr: not an integer"]


def test_targets_beyond_the_limits_are_refused_before_anything_is_sent(tmp_path, emulator):
    plan, _ = example_plan()
    bad = plan.model_copy(deep=True)
    bad.segments[0].trajectory.q[-1][1] = 2.0  # 114.6 deg on joint 2
    write_plan(bad, tmp_path / "bad.json")
    em = emulator()
    with pytest.raises(PlanFileError) as err:  # a plan beyond the limits is refused when read
        _send(tmp_path / "bad.json", em)
    assert "joint 2 = 2.0000 rad is outside its limits" in err.value.diagnostics[0].message
    assert em.received == []


# -- init --------------------------------------------------------------------------------
def _fresh(emulator):
    return emulator(state=p.INIT, opcode=p.JOINT_UNCALIBRATED | p.BRAKE_ACTIVE, joints=[5.0] * 7)


def test_init_brings_a_freshly_powered_robot_to_calibrated(emulator):
    em = _fresh(emulator)
    result = runner.invoke(
        app, ["send-edo", "--host", "127.0.0.1", "--port", str(em.port), "--init", "--yes"]
    )
    assert result.exit_code == 0, result.output
    assert "the e.DO is calibrated" in result.output
    # each command arrived in the state that accepts it, after the previous one's transition
    assert em.commands == [
        ("/bridge_init", p.INIT),
        ("/bridge_jnt_reset", p.BRAKED),
        ("/bridge_jnt_calib", p.NOT_CALIBRATED),
    ]
    assert em.state == p.CALIBRATED and em.joints[:6] == [0.0] * 6
    assert _publishes(em, "/bridge_init") == [
        {"mode": 0, "joints_mask": 127, "reduction_factor": 0.0}
    ]


def test_init_asks_the_operator_before_calibrating(emulator):
    em = _fresh(emulator)
    args = ["send-edo", "--host", "127.0.0.1", "--port", str(em.port), "--init"]
    result = runner.invoke(app, args, input="no\n")
    assert em.wait_until(lambda: not em.sockets)
    assert result.exit_code == 1
    assert "notch" in result.output and "calibration not confirmed" in result.output
    assert [topic for topic, _ in em.commands] == ["/bridge_init", "/bridge_jnt_reset"]
    assert em.state == p.NOT_CALIBRATED


def test_init_of_a_calibrated_robot_does_nothing(emulator):
    em = emulator()
    result = runner.invoke(
        app, ["send-edo", "--host", "127.0.0.1", "--port", str(em.port), "--init"]
    )
    assert result.exit_code == 0 and "(already)" in result.output
    assert em.commands == []


def test_dry_run_init_records_the_init_frames(tmp_path):
    record = tmp_path / "init.jsonl"
    result = runner.invoke(app, ["send-edo", "--dry-run", "--init", "--record", str(record)])
    assert result.exit_code == 0, result.output
    frames = [json.loads(line) for line in record.read_text().splitlines()]
    sent = [f["topic"] for f in frames if f["dir"] == "out" and f["op"] == "publish"]
    assert sent == ["/bridge_init", "/bridge_jnt_reset", "/bridge_jnt_calib"]
    states = [
        f["msg"]["current_state"]
        for f in frames
        if f.get("topic") == "/machine_state" and "msg" in f
    ]
    assert states[0] == p.INIT and states[-1] == p.CALIBRATED and p.BRAKED in states


def test_a_wait_without_a_terminal_is_a_clear_error(plan_file, emulator):
    plan, _ = example_plan()
    ids = [s.id for s in plan.segments]
    wait = ids.index("inspect-pair")
    start = [math.degrees(v) for v in plan.segments[wait].trajectory.q[0]] + [28.0]
    em = emulator(joints=start)
    args = ["send-edo", str(plan_file), "--host", "127.0.0.1", "--port", str(em.port), "--yes"]
    result = runner.invoke(app, [*args, "--segments", str(wait + 1)], input="")
    assert result.exit_code == 1, result.output
    assert "stdin is closed" in result.output
