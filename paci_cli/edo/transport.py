"""The rosbridge connection: roslibpy for a robot, a scripted robot for ``--dry-run``; a record.

roslibpy reconnects on its own and replays every send queued while disconnected (FACTS §6), so
the robot transport stops it from ever reconnecting: a lost link ends the session.
"""

from __future__ import annotations

import contextlib
import json
import threading
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, Protocol

from paci_cli.edo import protocol as p

OnMessage = Callable[[str, dict[str, Any]], None]


class Transport(Protocol):
    """A rosbridge v2 session."""

    def start(
        self, topics: Sequence[str], on_message: OnMessage, on_close: Callable[[], None]
    ) -> None:
        """Connect and subscribe to ``topics`` (never throttled)."""
        ...

    def publish(self, topic: str, message: dict[str, Any]) -> None:
        """Publish one message (only called while connected)."""
        ...

    @property
    def connected(self) -> bool:
        """The WebSocket is open."""
        ...

    def close(self) -> None:
        """Disconnect."""
        ...


class Recorder:
    """Every frame sent and received as JSON lines: sequence numbers, no clock.

    Topics in ``skip`` (the 100 Hz joint feedback of a closed loop) are counted, not written.
    """

    def __init__(self, path: Path | None, skip: Sequence[str] = ()) -> None:
        self.path = path
        self.skip = frozenset(skip)
        self.lines: list[str] = []
        self.lock = threading.Lock()

    def frame(self, direction: str, frame: dict[str, Any]) -> None:
        """Record one frame."""
        if self.path is None or frame.get("topic") in self.skip:
            return
        with self.lock:
            self.lines.append(
                json.dumps({"seq": len(self.lines), "dir": direction, **frame}, sort_keys=True)
            )

    def save(self) -> None:
        """Write the record atomically (nothing without a path)."""
        if self.path is not None:
            from paci_cli.io import atomic_write_text

            with self.lock:
                text = "\n".join(self.lines) + ("\n" if self.lines else "")
            atomic_write_text(self.path, text)


class RoslibpyTransport:
    """rosbridge v2 over WebSocket with roslibpy; never reconnects (no replayed motion)."""

    def __init__(self, host: str, port: int, recorder: Recorder, timeout: float = 5.0) -> None:
        self.host, self.port, self.recorder, self.timeout = host, port, recorder, timeout
        self._topics: dict[str, Any] = {}
        self._open = False
        self.ros: Any = None

    def start(
        self, topics: Sequence[str], on_message: OnMessage, on_close: Callable[[], None]
    ) -> None:
        """Connect and subscribe (acks and state unthrottled)."""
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
            raise p.EdoError(
                f"cannot connect to rosbridge at ws://{self.host}:{self.port} ({exc})",
                "check the address (e.DO: 10.42.0.49 wired, 192.168.12.1 Wi-Fi) and that the "
                "tablet app is disconnected",
            ) from None
        with contextlib.suppress(Exception):
            self.ros.factory.stopTrying()
        self._open = True
        for name in topics:
            kind = p.TYPES[name]
            topic = roslibpy.Topic(self.ros, name, kind, throttle_rate=0, reconnect_on_close=False)
            self.recorder.frame("out", {"op": "subscribe", "topic": name, "type": kind})

            def received(message: dict[str, Any], name: str = name) -> None:
                self.recorder.frame("in", {"op": "publish", "topic": name, "msg": message})
                on_message(name, message)

            topic.subscribe(received)
            self._topics[name] = topic

    def publish(self, topic: str, message: dict[str, Any]) -> None:
        """Publish (the caller has checked the connection)."""
        import roslibpy

        if topic not in self._topics:
            kind = p.TYPES[topic]
            self._topics[topic] = roslibpy.Topic(self.ros, topic, kind, reconnect_on_close=False)
            self._topics[topic].advertise()
            self.recorder.frame("out", {"op": "advertise", "topic": topic, "type": kind})
        self.recorder.frame("out", {"op": "publish", "topic": topic, "msg": message})
        self._topics[topic].publish(roslibpy.Message(message))

    @property
    def connected(self) -> bool:
        """The WebSocket is open and roslibpy agrees."""
        return self._open and self.ros is not None and bool(self.ros.is_connected)

    def close(self) -> None:
        """Disconnect (the Twisted reactor keeps running for later clients in this process)."""
        if self.ros is not None and self.ros.is_connected:
            self._open = False
            self.ros.close()


class DryRunTransport:
    """No network: a scripted e.DO answering at once, in the order the real one does.

    Moves get "received" then "executed"; a cancel "received" then "cancel done"; the init
    commands walk the machine states of eDO_core (INIT → COMMAND → NOT_CALIBRATED → BRAKED;
    brake release → COMMAND → NOT_CALIBRATED; calibration → COMMAND → NOT_CALIBRATED →
    CALIBRATED), so a dry run's record shows what a robot would see and answer.
    """

    def __init__(self, recorder: Recorder, state: int = p.CALIBRATED) -> None:
        self.recorder = recorder
        self.state = state
        self.opcode = 0 if state == p.CALIBRATED else p.JOINT_UNCALIBRATED | p.BRAKE_ACTIVE
        self._on_message: OnMessage = lambda *_: None
        self._topics: tuple[str, ...] = ()
        self._advertised: set[str] = set()

    def start(
        self, topics: Sequence[str], on_message: OnMessage, on_close: Callable[[], None]
    ) -> None:
        """Pretend to connect; report the machine state."""
        self._on_message = on_message
        self._topics = tuple(topics)
        for name in topics:
            self.recorder.frame("out", {"op": "subscribe", "topic": name, "type": p.TYPES[name]})
        self._state(self.state, self.opcode)

    def _deliver(self, topic: str, message: dict[str, Any]) -> None:
        if topic in self._topics:
            self.recorder.frame("in", {"op": "publish", "topic": topic, "msg": message})
            self._on_message(topic, message)

    def _state(self, state: int, opcode: int) -> None:
        self.state, self.opcode = state, opcode
        self._deliver(p.T_STATE, {"current_state": state, "opcode": opcode})

    def publish(self, topic: str, message: dict[str, Any]) -> None:
        """Record the frame and answer as the robot would."""
        if topic not in self._advertised:
            self._advertised.add(topic)
            self.recorder.frame("out", {"op": "advertise", "topic": topic, "type": p.TYPES[topic]})
        self.recorder.frame("out", {"op": "publish", "topic": topic, "msg": message})
        uncal = p.JOINT_UNCALIBRATED
        if topic == p.T_MOVE:
            self._deliver(p.T_ACK, {"type": p.RECEIVED, "data": 0})
            done = p.CANCEL_DONE if message["move_command"] == p.CANCEL else 11
            self._deliver(p.T_ACK, {"type": p.EXECUTED, "data": done})
            self._state(p.CALIBRATED, 0)  # idle again
        elif topic == p.T_INIT and self.state == p.INIT:
            for state in (p.COMMAND, p.NOT_CALIBRATED, p.BRAKED):
                self._state(state, uncal | p.BRAKE_ACTIVE)
        elif topic == p.T_RESET and self.state == p.BRAKED:
            self._state(p.COMMAND, uncal | p.BRAKE_ACTIVE)
            self._state(p.NOT_CALIBRATED, uncal)
        elif topic == p.T_CALIB and self.state == p.NOT_CALIBRATED:
            self._state(p.COMMAND, uncal)
            self._state(p.NOT_CALIBRATED, uncal)
            self._state(p.CALIBRATED, 0)

    @property
    def connected(self) -> bool:
        """Always."""
        return True

    def close(self) -> None:
        """Nothing to close."""
