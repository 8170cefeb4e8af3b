"""The emulated e.DO behaves like eDO_core 3.2.0 where paci relies on it (raw rosbridge frames)."""

from __future__ import annotations

import json

import pytest
from websockets.sync.client import connect

from paci_cli.edo import protocol as p


class Raw:
    """A bare rosbridge client: publish frames, collect what comes back."""

    def __init__(self, port):
        self.socket = connect(f"ws://127.0.0.1:{port}").__enter__()  # closed with the emulator
        for topic in (p.T_STATE, p.T_ACK):
            self.send({"op": "subscribe", "topic": topic, "type": p.TYPES[topic]})

    def send(self, frame):
        self.socket.send(json.dumps(frame))

    def publish(self, topic, msg):
        self.send({"op": "publish", "topic": topic, "msg": msg, "id": "x", "latch": False})

    def acks_until(self, wanted, limit=50):
        """Acks received until ``wanted`` (a (type, data) pair) or a state change ends them."""
        seen = []
        for _ in range(limit * 20):
            frame = json.loads(self.socket.recv(timeout=30))
            if frame.get("topic") == p.T_ACK:
                seen.append((frame["msg"]["type"], frame["msg"]["data"]))
                if seen[-1] == wanted:
                    return seen
        return seen

    def status(self):
        while True:
            frame = json.loads(self.socket.recv(timeout=30))
            if frame.get("op") == "status":
                return frame


def test_a_move_takes_its_time_outside_the_receive_loop(emulator):
    em = emulator()
    raw = Raw(em.port)
    target = [10.0, 0, 0, 0, 0, 0]
    raw.publish(p.T_MOVE, p.movement_command(p.MOVE, target, p.MASK_ARM, p.STOP_AT_TARGET, 100))
    raw.publish(p.T_MOVE, p.movement_command(p.MOVE, [0.0] * 6, p.MASK_ARM, p.STOP_AT_TARGET, 100))
    # both are received before the first finishes: the receive loop never waits for motion
    assert raw.acks_until((2, 11))[:2] == [(0, 0), (0, 0)]
    assert em.wait_until(lambda: em.state == p.CALIBRATED)
    assert p.MOVING in em.states


def test_targets_beyond_the_stroke_ends_fail_and_within_02_deg_are_clamped(emulator):
    em = emulator()
    raw = Raw(em.port)
    raw.publish(p.T_MOVE, p.movement_command(p.MOVE, [0, 99.5, 0, 0, 0, 0], p.MASK_ARM, 0, 100))
    assert raw.acks_until((-1, -51)) == [(0, 0), (-1, -51)]
    raw.publish(p.T_MOVE, p.movement_command(p.MOVE, [0, 0, 0, 0, 103.6, 0], p.MASK_ARM, 0, 100))
    assert raw.acks_until((2, 11)) == [(0, 0), (2, 11)]
    assert em.joints[4] == 103.5


def test_a_cancel_flushes_the_queue_but_is_ignored_while_braked(emulator):
    em = emulator()
    raw = Raw(em.port)
    for k in range(3):
        raw.publish(p.T_MOVE, p.movement_command(p.MOVE, [5.0 * (k + 1)] + [0] * 5, 63, 0, 10))
    raw.publish(p.T_MOVE, p.movement_command(p.CANCEL))
    acks = raw.acks_until((2, 60))
    assert acks[-4:] == [(0, 0), (2, 20), (2, 20), (2, 60)]
    em.loop.call_soon_threadsafe(em._brake)
    assert em.wait_until(lambda: em.state == p.BRAKED)
    raw.publish(p.T_MOVE, p.movement_command(p.CANCEL))
    raw.publish(p.T_MOVE, p.movement_command(p.MOVE, [1.0] + [0] * 5, 63, 0, 100))
    raw.publish(p.T_INIT, p.joint_init())  # answered by nothing either: INIT only takes it
    assert em.wait_until(lambda: len(em.received) >= 9)
    assert em.moves[-1]["target"]["joints_data"] == [15.0, 0, 0, 0, 0, 0]  # the move was ignored


def test_unknown_fields_are_refused_like_ros1_rosbridge(emulator):
    em = emulator(payload_field=False)
    raw = Raw(em.port)
    message = {**p.movement_command(p.MOVE, [1.0] + [0] * 5), "payload": {"mass": 0.0}}
    raw.publish(p.T_MOVE, message)
    assert "payload: no such field" in raw.status()["msg"]
    assert em.moves == []


def test_a_jog_stops_by_itself_without_a_refresh(emulator):
    em = emulator()
    raw = Raw(em.port)
    jog = p.movement_command(p.JOG, [20.0, 0, 0, 0, 0, 0], p.MASK_ARM, p.JOG_DELAY, 0)
    raw.publish(p.T_JOG, jog)
    assert em.wait_until(lambda: em.state == p.JOGGING)
    assert em.wait_until(lambda: em.state == p.CALIBRATED)  # 0.15 s after the only refresh
    moved = em.joints[0]
    assert moved > 0.0  # towards the positive stroke end
    raw.publish(p.T_MOVE, p.movement_command(p.MOVE, [0.0] * 6, p.MASK_ARM, 0, 100))
    assert raw.acks_until((2, 11)) == [(0, 0), (2, 11)]


@pytest.mark.parametrize("state", [p.INIT, p.NOT_CALIBRATED])
def test_moves_are_ignored_without_an_ack_before_calibration(emulator, state):
    em = emulator(state=state, opcode=p.JOINT_UNCALIBRATED)
    raw = Raw(em.port)
    raw.publish(p.T_MOVE, p.movement_command(p.MOVE, [1.0] + [0] * 5))
    raw.publish(p.T_MOVE, p.movement_command(p.CANCEL))
    assert em.wait_until(lambda: len(em.received) >= 4)
    assert em.moves == [] and em.states[-1] == state


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from paci_cli.edo.motion import SPEED, Motion, Queued  # noqa: E402

joint_targets = st.lists(st.floats(-90.0, 90.0), min_size=6, max_size=6)


@settings(max_examples=40, deadline=None)
@given(
    st.lists(
        st.tuples(joint_targets, st.sampled_from([0, 255]), st.integers(1, 100)),
        min_size=1,
        max_size=5,
    )
)
def test_emulated_moves_keep_the_speed_limits_scaled_by_the_override_and_all_end(moves):
    arm = Motion([0.0] * 7)
    for target, delay, ovr in moves:
        arm.queue.append(Queued([*target, 0.0], delay, ovr))
    done, now = 0, 0.0
    for _ in range(200_000):
        head = arm.queue[0].ovr if arm.queue else 100
        done += len(arm.step(now, 0.01))
        now += 0.01
        for v, limit in zip(arm.velocity, SPEED, strict=True):
            assert abs(v) <= limit * head / 100.0 * (1 + 1e-6) + 1e-6
        if not arm.busy:
            break
    assert done == len(moves)
    assert arm.joints[:6] == pytest.approx(moves[-1][0], abs=1e-6)
