"""The Comau e.DO over rosbridge v2 (roslibpy): open-loop joint and gripper moves, acknowledged.

Facts: ``shared/edo/FACTS.md`` (§4 messages, §5 codes and the ack sequence, §6 safety). What
this client does that Comau's own does not: it subscribes to the acks before sending (never
throttled), clears them per command, treats pause/resume/cancel replies as no completion,
times out when a move gets no ack (an uncalibrated robot ignores moves silently), never
publishes while disconnected and never reconnects mid-stream (roslibpy would replay queued
sends after a reconnect), and cancels in a ``finally``.
"""

from __future__ import annotations

import contextlib
import json
import math
import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple, Protocol

from paci_cli.errors import BackendError, Diagnostic

MOVE, CANCEL = 77, 67
JOINT, CARTESIAN_LINEAR = 74, 76
FLY, STOP_AT_TARGET = 255, 0
MASK_ARM, MASK_GRIPPER = 63, 64
STATE_CALIBRATED, STATE_MOVE, STATE_ERROR, STATE_BRAKED = 2, 3, 5, 6
HARD_STOP_BITS = 64 | 128 | 256  # brake active, emergency stop, fence
NOT_COMPLETION = {40, 50, 60}  # pause done, resume reply, cancel done
ORL_ERRORS = {
    -51: "joint out of range",
    -52: "Cartesian target out of the work range",
    -59: "singular position",
    -101: "unknown move type",
    -102: "ORL not initialised",
    -103: "move failed",
    -104: "generic error",
}
STATE_NAMES = {
    0: "INIT",
    1: "NOT_CALIBRATED",
    2: "CALIBRATED",
    3: "MOVE",
    4: "JOG",
    5: "MACHINE_ERROR",
    6: "BRAKED",
    7: "BRAKES_CHECK",
    8: "MOVE_TEST",
    255: "COMMAND",
}


class EdoError(BackendError):
    """The robot refused, failed or did not answer; the stream stops."""

    def __init__(self, message: str, hint: str | None = None) -> None:
        super().__init__(message, [Diagnostic("e.DO", 0, 0, "edo", message, hint)])


def movement_command(
    command: int = MOVE,
    joints_deg: list[float] | None = None,
    mask: int = MASK_ARM,
    delay: int = STOP_AT_TARGET,
    speed: int = 100,
) -> dict[str, Any]:
    """An edo_core_msgs/MovementCommand as rosbridge JSON (every field, units of the robot)."""
    zero_pose = {"x": 0.0, "y": 0.0, "z": 0.0, "a": 0.0, "e": 0.0, "r": 0.0}
    data = [float(v) for v in (joints_deg or [])]
    return {
        "move_command": command,
        "move_type": JOINT if command == MOVE else 0,
        "ovr": speed if command == MOVE else 0,
        "delay": delay,
        "remote_tool": 0,
        "cartesian_linear_speed": 0.0,
        "target": {
            "data_type": JOINT if command == MOVE else 0,
            "cartesian_data": {**zero_pose, "config_flags": ""},
            "joints_mask": mask if command == MOVE else 0,
            "joints_data": data,
        },
        "via": {
            "data_type": 0,
            "cartesian_data": {**zero_pose, "config_flags": ""},
            "joints_mask": 0,
            "joints_data": [],
        },
        "tool": dict(zero_pose),
        "frame": dict(zero_pose),
        "payload": {
            "mass": 0.0,
            "x": 0.0,
            "y": 0.0,
            "z": 0.0,
            "xx": 0.0,
            "yy": 0.0,
            "zz": 0.0,
            "xy": 0.0,
            "xz": 0.0,
            "yz": 0.0,
        },
    }


class Transport(Protocol):
    """The rosbridge connection: roslibpy for a robot, a simulation for ``--dry-run``."""

    def start(
        self, on_message: Callable[[str, dict[str, Any]], None], on_close: Callable[[], None]
    ) -> None:
        """Connect, subscribe to state and acks, advertise the command topic."""
        ...

    def publish(self, topic: str, message_type: str, message: dict[str, Any]) -> None:
        """Publish one message (only called while connected)."""
        ...

    @property
    def connected(self) -> bool:
        """The WebSocket is open."""
        ...

    def close(self) -> None:
        """Disconnect."""
        ...


SUBSCRIPTIONS = (
    ("/machine_state", "edo_core_msgs/MachineState"),
    ("/machine_movement_ack", "edo_core_msgs/MovementFeedback"),
)


class Recorder:
    """Writes every frame sent and received as JSON lines (sequence numbers, no clock)."""

    def __init__(self, path: Path | None) -> None:
        self.path = path
        self.lines: list[str] = []
        self.lock = threading.Lock()

    def frame(self, direction: str, frame: dict[str, Any]) -> None:
        """Record one frame."""
        with self.lock:
            self.lines.append(
                json.dumps({"seq": len(self.lines), "dir": direction, **frame}, sort_keys=True)
            )

    def save(self) -> None:
        """Write the record atomically."""
        if self.path is not None:
            from paci_cli.io import atomic_write_text

            atomic_write_text(self.path, "\n".join(self.lines) + ("\n" if self.lines else ""))


class RoslibpyTransport:
    """rosbridge v2 over WebSocket with roslibpy; never reconnects (no replayed motion)."""

    def __init__(self, host: str, port: int, recorder: Recorder, timeout: float = 5.0) -> None:
        self.host, self.port, self.recorder, self.timeout = host, port, recorder, timeout
        self._topics: dict[str, Any] = {}
        self._open = False

    def start(
        self, on_message: Callable[[str, dict[str, Any]], None], on_close: Callable[[], None]
    ) -> None:
        """Connect and subscribe (acks unthrottled)."""
        import roslibpy

        self.ros = roslibpy.Ros(host=self.host, port=self.port)

        def closed(*_: Any) -> None:
            self._open = False
            with contextlib.suppress(Exception):  # a reconnection would replay queued sends
                self.ros.factory.stopTrying()
            on_close()

        self.ros.on("close", closed)
        try:
            self.ros.run(timeout=self.timeout)
        except Exception as exc:
            raise EdoError(
                f"cannot connect to rosbridge at ws://{self.host}:{self.port} ({exc})",
                "check the address (e.DO: 10.42.0.49 wired, 192.168.12.1 Wi-Fi) and that the "
                "tablet app is disconnected",
            ) from None
        self._open = True
        for name, kind in SUBSCRIPTIONS:
            topic = roslibpy.Topic(self.ros, name, kind, throttle_rate=0, reconnect_on_close=False)
            self.recorder.frame("out", {"op": "subscribe", "topic": name, "type": kind})

            def received(message: dict[str, Any], name: str = name) -> None:
                self.recorder.frame("in", {"op": "publish", "topic": name, "msg": message})
                on_message(name, message)

            topic.subscribe(received)
            self._topics[name] = topic

    def publish(self, topic: str, message_type: str, message: dict[str, Any]) -> None:
        """Publish (the caller has checked the connection)."""
        import roslibpy

        if topic not in self._topics:
            self._topics[topic] = roslibpy.Topic(
                self.ros, topic, message_type, reconnect_on_close=False
            )
            self._topics[topic].advertise()
            self.recorder.frame("out", {"op": "advertise", "topic": topic, "type": message_type})
        self.recorder.frame("out", {"op": "publish", "topic": topic, "msg": message})
        self._topics[topic].publish(roslibpy.Message(message))

    @property
    def connected(self) -> bool:
        """The WebSocket is open and roslibpy agrees."""
        return self._open and bool(self.ros.is_connected)

    def close(self) -> None:
        """Disconnect (the reactor keeps running for other clients in this process)."""
        if getattr(self, "ros", None) is not None and self.ros.is_connected:
            self._open = False
            self.ros.close()


class DryRunTransport:
    """No network: a calibrated robot that accepts and executes every move at once."""

    def __init__(self, recorder: Recorder) -> None:
        self.recorder = recorder
        self._on_message: Callable[[str, dict[str, Any]], None] = lambda *_: None
        self._advertised: set[str] = set()

    def start(
        self, on_message: Callable[[str, dict[str, Any]], None], on_close: Callable[[], None]
    ) -> None:
        """Pretend to connect; report a calibrated machine."""
        self._on_message = on_message
        for name, kind in SUBSCRIPTIONS:
            self.recorder.frame("out", {"op": "subscribe", "topic": name, "type": kind})
        self._deliver("/machine_state", {"current_state": STATE_CALIBRATED, "opcode": 0})

    def _deliver(self, topic: str, message: dict[str, Any]) -> None:
        self.recorder.frame("in", {"op": "publish", "topic": topic, "msg": message})
        self._on_message(topic, message)

    def publish(self, topic: str, message_type: str, message: dict[str, Any]) -> None:
        """Record the frame and answer as the robot would (received, then executed)."""
        if topic not in self._advertised:
            self._advertised.add(topic)
            self.recorder.frame("out", {"op": "advertise", "topic": topic, "type": message_type})
        self.recorder.frame("out", {"op": "publish", "topic": topic, "msg": message})
        if topic == "/bridge_move":
            self._deliver("/machine_movement_ack", {"type": 0, "data": 0})
            done = 60 if message["move_command"] == CANCEL else 11
            self._deliver("/machine_movement_ack", {"type": 2, "data": done})

    @property
    def connected(self) -> bool:
        """Always."""
        return True

    def close(self) -> None:
        """Nothing to close."""


class Ack(NamedTuple):
    """A MovementFeedback: type and data (FACTS §5)."""

    type: int
    data: int


@dataclass
class EdoOptions:
    """Tunables of the e.DO client.

    Attributes:
        received_timeout: a move gets its "received" ack within this [s].
        executed_margin: a move's "executed" ack is due within its planned duration times 2
            plus this [s].
        state_timeout: the machine state must arrive within this [s].
        window: moves in flight at most (the robot buffers five).
    """

    received_timeout: float = 2.0
    executed_margin: float = 5.0
    state_timeout: float = 3.0
    window: int = 3


@dataclass
class _Pending:
    duration: float
    sent_at: float


@dataclass
class EdoClient:
    """Sends acknowledged moves to an e.DO through a :class:`Transport`."""

    transport: Transport
    options: EdoOptions = field(default_factory=EdoOptions)

    def __post_init__(self) -> None:
        self.lock = threading.Condition()
        self.acks: deque[Ack] = deque()
        self.state: tuple[int, int] | None = None
        self.lost = False
        self.pending: deque[_Pending] = deque()
        self.timeline: list[tuple[str, float]] = []
        """(``ack`` or ``publish``, monotonic time [s]) of every move ack and publish."""

    # -- incoming ----------------------------------------------------------------------
    def _message(self, topic: str, message: dict[str, Any]) -> None:
        with self.lock:
            if topic == "/machine_state":
                self.state = (int(message.get("current_state", -1)), int(message.get("opcode", 0)))
            elif topic == "/machine_movement_ack":
                self.acks.append(Ack(int(message.get("type", 0)), int(message.get("data", 0))))
                self.timeline.append(("ack", time.monotonic()))
            self.lock.notify_all()

    def _closed(self) -> None:
        with self.lock:
            self.lost = True
            self.lock.notify_all()

    # -- lifecycle ---------------------------------------------------------------------
    def connect(self) -> None:
        """Connect and require a calibrated robot with no hard-stop bit."""
        self.transport.start(self._message, self._closed)
        self.require_ready()

    def require_ready(self) -> None:
        """Wait for the machine state; refuse anything but CALIBRATED without hard stops."""
        deadline = time.monotonic() + self.options.state_timeout
        with self.lock:
            while self.state is None and not self.lost:
                left = deadline - time.monotonic()
                if left <= 0:
                    raise EdoError(
                        "no /machine_state from the robot",
                        "is the e.DO powered and its ROS nodes up?",
                    )
                self.lock.wait(left)
            self._check_state()

    def _check_state(self) -> None:
        if self.lost:
            raise EdoError(
                "the connection to the robot was lost",
                "moves already accepted may still run to their end (FACTS §6); check the robot",
            )
        assert self.state is not None
        state, opcode = self.state
        if state in (STATE_ERROR, STATE_BRAKED) or opcode & HARD_STOP_BITS:
            raise EdoError(
                f"the robot is {STATE_NAMES.get(state, state)} (opcode {opcode})",
                "release the brakes / clear the error on the robot, then start again",
            )
        if state not in (STATE_CALIBRATED, STATE_MOVE):
            raise EdoError(
                f"the robot is {STATE_NAMES.get(state, state)}, not calibrated",
                "run `paci send-edo --init` (joint init, brake release, calibration)",
            )

    # -- commands ----------------------------------------------------------------------
    def _publish(self, message: dict[str, Any]) -> None:
        if self.lost or not self.transport.connected:
            self.lost = True
            self._check_state()
        self.timeline.append(("publish", time.monotonic()))
        self.transport.publish("/bridge_move", "edo_core_msgs/MovementCommand", message)

    def _next_ack(self, deadline: float, what: str) -> Ack:
        with self.lock:
            while not self.acks:
                self._check_state()
                left = deadline - time.monotonic()
                if left <= 0:
                    raise EdoError(
                        f"no acknowledgement of {what} in time",
                        "an uncalibrated or braked e.DO ignores moves without answering",
                    )
                self.lock.wait(min(left, 0.05))
            ack = self.acks.popleft()
        if ack.type < 0:
            kinds = {-1: "failed", -2: "was rejected", -3: "was refused (buffer full)"}
            detail = ORL_ERRORS.get(ack.data, f"code {ack.data}") if ack.type == -1 else ""
            raise EdoError(
                f"the robot {kinds.get(ack.type, 'refused')} {what}"
                + (f": {detail}" if detail else "")
            )
        return ack

    def move(
        self,
        joints_deg: list[float],
        duration: float,
        fly: bool,
        speed: int,
        gripper_mm: float | None = None,
    ) -> None:
        """Send one joint move (or a gripper move) and keep at most ``window`` in flight."""
        if gripper_mm is not None:
            data, mask = [0.0] * 6 + [gripper_mm], MASK_GRIPPER
        else:
            data, mask = list(joints_deg), MASK_ARM
        message = movement_command(MOVE, data, mask, FLY if fly else STOP_AT_TARGET, speed)
        with self.lock:
            self._check_state()
        self._publish(message)
        self.pending.append(_Pending(duration, time.monotonic()))
        # "received" comes first; completions of earlier moves may interleave
        deadline = time.monotonic() + self.options.received_timeout
        while True:
            ack = self._next_ack(deadline, "the move")
            if ack.type == 0:
                break
            self._settle(ack)
        while len(self.pending) >= self.options.window:
            self._wait_executed()

    def _settle(self, ack: Ack) -> None:
        if ack.type == 2 and ack.data not in NOT_COMPLETION and self.pending:
            self.pending.popleft()

    def _wait_executed(self) -> None:
        oldest = self.pending[0]
        deadline = oldest.sent_at + 2 * oldest.duration + self.options.executed_margin
        while self.pending and self.pending[0] is oldest:
            self._settle(self._next_ack(deadline, "the move's completion"))

    def finish(self) -> None:
        """Wait until every move sent has been executed."""
        while self.pending:
            self._wait_executed()

    def cancel(self, timeout: float = 1.0) -> bool:
        """Send a cancel (empties the robot's queue) and wait for "cancel done" [s].

        Returns:
            True when the robot confirmed the cancel.
        """
        if self.lost or not self.transport.connected:
            return False
        with self.lock:
            self.acks.clear()
        self.transport.publish(
            "/bridge_move", "edo_core_msgs/MovementCommand", movement_command(CANCEL)
        )
        deadline = time.monotonic() + timeout
        with self.lock:
            while True:
                while self.acks:
                    if self.acks.popleft() == Ack(2, 60):
                        return True
                left = deadline - time.monotonic()
                if left <= 0 or self.lost:
                    return False
                self.lock.wait(min(left, 0.05))

    def close(self) -> None:
        """Disconnect."""
        self.transport.close()

    def _wait_state(self, wanted: set[int], timeout: float, what: str) -> None:
        deadline = time.monotonic() + timeout
        with self.lock:
            while self.state is None or self.state[0] not in wanted:
                if self.lost:
                    self._check_state()
                left = deadline - time.monotonic()
                if left <= 0:
                    now = STATE_NAMES.get(self.state[0], self.state[0]) if self.state else "unknown"
                    raise EdoError(
                        f"{what}: the robot stayed {now}", "see the robot's tablet for its error"
                    )
                self.lock.wait(min(left, 0.05))

    def initialise(self, timeout: float = 30.0) -> None:
        """Joint init (7 axes), brake release, calibration at the notches (FACTS §3).

        Each step waits for the machine state it leads to, not for a fixed time.
        """
        self.transport.start(self._message, self._closed)
        self._wait_state(set(STATE_NAMES), self.options.state_timeout, "no machine state")
        steps = (
            (
                "/bridge_init",
                "edo_core_msgs/JointInit",
                {"mode": 0, "joints_mask": 127, "reduction_factor": 0.0},
                {1, STATE_CALIBRATED},
                "joint init",
            ),
            (
                "/bridge_jnt_reset",
                "edo_core_msgs/JointReset",
                {"joints_mask": 127, "disengage_steps": 2000, "disengage_offset": 3.5},
                {1, STATE_CALIBRATED},
                "brake release",
            ),
            (
                "/bridge_jnt_calib",
                "edo_core_msgs/JointCalibration",
                {"joints_mask": 127},
                {STATE_CALIBRATED},
                "calibration",
            ),
        )
        for topic, kind, message, wanted, what in steps:
            if not self.transport.connected:
                self._closed()
                self._check_state()
            self.transport.publish(topic, kind, message)
            self._wait_state(wanted, timeout, what)


class Heartbeat:
    """The robot's opt-in watchdog (FACTS §6): it brakes if paci stops beating for 1 s."""

    def __init__(self, transport: Transport, period: float = 0.3) -> None:
        self.transport = transport
        self.period = period
        self.stop_event = threading.Event()
        self.thread = threading.Thread(target=self._beat, daemon=True)

    def __enter__(self) -> Heartbeat:
        self.transport.publish("/tablet_HB_start", "std_msgs/Bool", {"data": True})
        self.thread.start()  # beats at once, then every period
        return self

    def _beat(self) -> None:
        while True:
            if self.transport.connected:
                self.transport.publish("/tablet_HB", "std_msgs/Int8", {"data": 1})
            if self.stop_event.wait(self.period):
                return

    def __exit__(self, *exc: object) -> None:
        self.stop_event.set()
        self.thread.join(timeout=2.0)
        if self.transport.connected:
            self.transport.publish("/tablet_HB_start", "std_msgs/Bool", {"data": False})


def degrees(q: list[float]) -> list[float]:
    """Joint values [rad] → the robot's degrees, rounded to 1e-4 deg."""
    return [round(math.degrees(v), 4) for v in q]
