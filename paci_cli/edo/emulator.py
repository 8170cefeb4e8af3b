"""An e.DO on 127.0.0.1: a rosbridge v2 server over a real WebSocket, eDO_core's behaviour.

What it reproduces (eDO_core 3.2.0, FACTS §2–6): the machine state on a 0.1 s timer and joint
feedback on ``/usb_jnt_state`` every 10 ms; INIT → COMMAND → NOT_CALIBRATED → BRAKED after a
joint init, brake release only in BRAKED, calibration only in NOT_CALIBRATED (it zeroes the
joints where they stand); moves only in CALIBRATED/MOVE (ignored without an ack elsewhere),
buffered (five at most), executed by a motion task outside the receive loop along the queued
targets at the joint speed and acceleration limits scaled by each move's override (the speed
by the override, the acceleration by its square), fly moves blended, {0,0} on receipt, {1,12}
for a fly move with fewer than three queued, {2,11} at each target; targets more than 0.2°
beyond a stroke end fail with {−1, −51} (within it they are clamped); a cancel flushes ({2,20}
per queued move, then {2,60}) and is ignored while BRAKED; jogs run toward the stroke ends and
stop 0.15 s after the last refresh; the opt-in heartbeat brakes after a silent second. Frames
are checked like ROS 1 rosbridge: a message with a field its type lacks (``payload`` before
edo_core_msgs 3.1.2) or of the wrong type is refused with a status error; missing fields take
their defaults. The arm's motion is :mod:`paci_cli.edo.motion`, the field checks
:mod:`paci_cli.edo.schema`. Needs the ``websockets`` package (``pip install 'paci[emulator]'``).
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import threading
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from paci_cli.edo import protocol as p
from paci_cli.edo.motion import BUFFER, Motion, Queued
from paci_cli.edo.schema import MOVEMENT_COMMAND, PAYLOAD, SCHEMAS, check_fields, with_defaults

UNCALIBRATED_FLAG = 1 << 7


@dataclass
class Emulator:
    """The emulated robot; ``start()`` serves it, ``stop()`` kills it (like a power cut).

    Attributes:
        state, opcode: the machine state to start in.
        payload_field: edo_core_msgs 3.1.2 or newer (MovementCommand has ``payload``).
        reject, error_code, buffer_full_after, brake_after, drop_after: scenarios: reject
            every move, fail each with an ORL code, refuse the n+1-th as buffer full, brake at
            the n+1-th, close the connection at the n+1-th, stop the joint feedback after the
            n-th (``mute_after``).
        extra_acks: per move number (1-based), acks sent after its receipt (strays,
            duplicates, late drops).
        command_time: how long an init/brake release/calibration keeps the state COMMAND [s].
    """

    state: int = p.CALIBRATED
    opcode: int = 0
    payload_field: bool = False
    reject: bool = False
    error_code: int | None = None
    buffer_full_after: int | None = None
    brake_after: int | None = None
    drop_after: int | None = None
    mute_after: int | None = None
    extra_acks: dict[int, list[tuple[int, int]]] = field(default_factory=dict)
    command_time: float = 0.3
    state_period: float = 0.1
    joint_period: float = 0.01
    joints: list[float] = field(default_factory=lambda: [0.0] * 7)
    received: list[dict[str, Any]] = field(default_factory=list)
    moves: list[dict[str, Any]] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)
    states: list[int] = field(default_factory=list)
    """Every state published, in order."""
    commands: list[tuple[str, int]] = field(default_factory=list)
    """(topic, machine state when it arrived) of every init/brake release/calibration."""
    connections: int = 0
    keep_trace: bool = False
    trace: list[tuple[float, list[float]]] = field(default_factory=list)
    """(loop time [s], joints) after every motion tick, when ``keep_trace`` (benchmarks)."""

    def __post_init__(self) -> None:
        self.changed = threading.Condition()
        self.calibrated = self.state in (p.CALIBRATED, p.MOVING)
        self.arm = Motion(self.joints)
        self.heartbeat_until: float | None = None
        self.sockets: dict[Any, set[str]] = {}

    # -- lifecycle ---------------------------------------------------------------------
    def start(self, port: int = 0) -> int:
        """Serve on 127.0.0.1 (``port`` 0: any free one); return the port."""
        self.loop = asyncio.new_event_loop()
        ready = threading.Event()
        self.thread = threading.Thread(target=self._serve, args=(ready, port), daemon=True)
        self.thread.start()
        if not ready.wait(30):
            raise RuntimeError("the emulator did not start")
        return self.port

    def _serve(self, ready: threading.Event, port: int) -> None:
        import websockets

        asyncio.set_event_loop(self.loop)

        async def main() -> None:
            self.server = await websockets.serve(self._client, "127.0.0.1", port)
            self.port = int(self.server.sockets[0].getsockname()[1])
            tasks = [
                asyncio.ensure_future(self._state_timer()),
                asyncio.ensure_future(self._motion()),
            ]
            ready.set()
            await self.server.wait_closed()
            for task in tasks:
                task.cancel()

        self.loop.run_until_complete(main())

    def stop(self) -> None:
        """Close the server and every connection at once."""

        def close() -> None:
            self.server.close()
            for socket in list(self.sockets):
                socket.transport.abort()

        self.loop.call_soon_threadsafe(close)
        self.thread.join(timeout=10)

    def wait_until(self, condition: Callable[[], bool], timeout: float = 30.0) -> bool:
        """Wait until ``condition()`` holds (checked at every change) [s]."""
        with self.changed:
            return bool(self.changed.wait_for(condition, timeout))

    def _notify(self) -> None:
        with self.changed:
            self.changed.notify_all()

    # -- outgoing ----------------------------------------------------------------------
    async def _send(self, topic: str, msg: dict[str, Any]) -> None:
        text = json.dumps({"op": "publish", "topic": topic, "msg": msg})
        for socket, topics in list(self.sockets.items()):
            if topic in topics:
                with contextlib.suppress(Exception):  # closing: its handler cleans up
                    await socket.send(text)

    async def _ack(self, kind: int, data: int) -> None:
        await self._send(p.T_ACK, {"type": kind, "data": data})

    def _set_state(self, state: int, opcode: int | None = None) -> None:
        self.state = state
        if opcode is not None:
            self.opcode = opcode
        self._notify()

    async def _state_timer(self) -> None:
        while True:
            self.states.append(self.state)
            await self._send(p.T_STATE, {"current_state": self.state, "opcode": self.opcode})
            self._notify()
            await asyncio.sleep(self.state_period)

    # -- motion (outside the receive loop) ---------------------------------------------
    @property
    def queue(self) -> deque[Queued]:
        """The moves the arm has accepted and not finished."""
        return self.arm.queue

    async def _motion(self) -> None:
        last = self.loop.time()
        while True:
            await asyncio.sleep(self.joint_period)
            now = self.loop.time()
            dt, last = min(now - last, 0.05), now
            if self.heartbeat_until is not None and now > self.heartbeat_until:
                self.heartbeat_until = None
                self._brake()
            if self.arm.jog_ended(now):
                self._set_state(p.CALIBRATED)
            acks = self.arm.step(now, dt)
            self.joints = self.arm.joints  # where the arm is, before a client hears it is there
            for kind, data in acks:
                await self._ack(kind, data)
            if not self.arm.busy and self.state == p.MOVING:
                self._set_state(p.CALIBRATED)
            if self.keep_trace:
                self.trace.append((now, list(self.joints)))
            flags = 0 if self.calibrated else UNCALIBRATED_FLAG
            joints = [
                {"position": q, "velocity": v, "current": 0.0, "commandFlag": flags, "R_jnt": 0.0}
                for q, v in zip(self.arm.joints, self.arm.velocity, strict=True)
            ]
            if self.mute_after is None or len(self.moves) < self.mute_after:
                await self._send(p.T_JOINTS, {"joints_mask": p.MASK_ALL, "joints": joints})
            self._notify()

    def _brake(self) -> None:
        self.arm.halt()
        self._set_state(p.BRAKED, self.opcode | p.BRAKE_ACTIVE)

    # -- incoming ----------------------------------------------------------------------
    async def _client(self, socket: Any) -> None:
        import websockets

        self.connections += 1
        self.sockets[socket] = set()
        self._notify()
        try:
            async for text in socket:
                frame = json.loads(text)
                self.received.append(frame)
                await self._frame(socket, frame)
                self._notify()
        except websockets.ConnectionClosed:
            pass
        finally:
            self.sockets.pop(socket, None)
            self._notify()

    async def _frame(self, socket: Any, frame: dict[str, Any]) -> None:
        op, topic = frame.get("op"), frame.get("topic", "")
        if op == "subscribe":
            self.sockets[socket].add(topic)
            if topic == p.T_STATE:
                await self._send(p.T_STATE, {"current_state": self.state, "opcode": self.opcode})
            return
        if op != "publish":
            return
        kind = p.TYPES.get(topic)
        spec = MOVEMENT_COMMAND | ({"payload": PAYLOAD} if self.payload_field else {})
        schema = spec if kind == p.MOVE_TYPE else SCHEMAS.get(kind or "", {})
        problems = check_fields(frame.get("msg"), schema)
        if problems:
            self.problems += problems
            text = f"{topic}: {'; '.join(problems)}"
            await socket.send(json.dumps({"op": "status", "level": "error", "msg": text}))
            return
        msg = with_defaults(frame["msg"], schema)
        if topic == p.T_MOVE:
            await self._move(socket, msg)
        elif topic == p.T_JOG:
            self._jog(msg)
        elif topic in (p.T_INIT, p.T_RESET, p.T_CALIB):
            self._command(topic)
        elif topic == p.T_HB_START:
            self.heartbeat_until = self.loop.time() + 1.0 if msg["data"] else None
        elif topic == p.T_HB and self.heartbeat_until is not None:
            self.heartbeat_until = self.loop.time() + 1.0

    def _command(self, topic: str) -> None:
        self.commands.append((topic, self.state))
        accepted = {p.T_INIT: p.INIT, p.T_RESET: p.BRAKED, p.T_CALIB: p.NOT_CALIBRATED}
        if self.state != accepted[topic]:
            return  # the state ignores it
        self.loop.create_task(self._run_command(topic))

    async def _run_command(self, topic: str) -> None:
        uncal = 0 if self.calibrated else p.JOINT_UNCALIBRATED
        self._set_state(p.COMMAND)
        await asyncio.sleep(self.command_time)
        if topic == p.T_INIT:
            self._set_state(p.NOT_CALIBRATED, uncal | p.BRAKE_ACTIVE)
            await asyncio.sleep(self.state_period)  # one cycle, then the brakes are found on
            self._set_state(p.BRAKED)
        elif topic == p.T_RESET:
            self._set_state(p.NOT_CALIBRATED, uncal)
            if self.calibrated:
                await asyncio.sleep(self.state_period)
                self._set_state(p.CALIBRATED, 0)
        else:
            self.calibrated = True
            self.arm.joints = [0.0] * 6 + self.arm.joints[6:]  # the zero is where they stand
            self.joints = self.arm.joints
            self._set_state(p.NOT_CALIBRATED, 0)
            await asyncio.sleep(self.state_period)
            self._set_state(p.CALIBRATED, 0)

    def _jog(self, msg: dict[str, Any]) -> None:
        if self.state not in (p.CALIBRATED, p.JOGGING) or msg["move_command"] != p.JOG:
            return  # a jog stop is not acted on; the timeout ends a jog
        values = tuple(float(v) for v in msg["target"]["joints_data"])
        self.arm.start_jog(values, self.loop.time())
        self._set_state(p.JOGGING)

    async def _move(self, socket: Any, msg: dict[str, Any]) -> None:
        command = msg["move_command"]
        if command == p.CANCEL:
            if self.state in (p.CALIBRATED, p.MOVING):
                await self._ack(p.RECEIVED, 0)
                for _ in range(max(0, self.arm.halt() - 1)):  # the moving one just stops
                    await self._ack(p.EXECUTED, p.DROPPED_BY_CANCEL)
                await self._ack(p.EXECUTED, p.CANCEL_DONE)
                if self.state == p.MOVING:
                    self._set_state(p.CALIBRATED)
            return  # BRAKED (eDO_core 3.2.0), INIT, NOT_CALIBRATED: ignored
        if self.state not in (p.CALIBRATED, p.MOVING) or command != p.MOVE:
            return  # ignored, no ack (FACTS §5.1)
        self.moves.append(msg)
        n = len(self.moves)
        if self.drop_after is not None and n > self.drop_after:
            socket.transport.abort()
            return
        if self.brake_after is not None and n > self.brake_after:
            self._brake()
            return
        if self.reject or msg["move_type"] != p.JOINT:
            await self._ack(p.REJECTED, 0)
            return
        buffer_full = self.buffer_full_after is not None and n > self.buffer_full_after
        await self._ack(p.RECEIVED, 0)
        if buffer_full or len(self.queue) >= BUFFER:
            await self._ack(p.EXECUTED, p.DROPPED_BUFFER_FULL)
            await self._ack(p.BUFFER_FULL, 0)
            return
        if self.error_code is not None:
            await self._ack(p.FAILED, self.error_code)
            return
        target = self.arm.target(msg)
        if target is None:
            await self._ack(p.FAILED, -51)
            return
        previous = self.queue[-1].ovr if self.queue else 100  # ovr 0 keeps the previous one
        self.queue.append(Queued(target, msg["delay"], msg["ovr"] or previous))
        self._set_state(p.MOVING)
        if msg["delay"] == p.FLY and len(self.queue) < 3:
            await self._ack(p.NEED_DATA, 12)
        for kind, data in self.extra_acks.get(n, []):
            await self._ack(kind, data)


def main() -> None:
    """``python -m paci_cli.edo.emulator [--port 9090] [--fresh]``: serve until Ctrl-C."""
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--port", type=int, default=9090)
    parser.add_argument("--fresh", action="store_true", help="start powered up, in INIT")
    args = parser.parse_args()
    emulator = Emulator(
        state=p.INIT if args.fresh else p.CALIBRATED,
        opcode=p.JOINT_UNCALIBRATED | p.BRAKE_ACTIVE if args.fresh else 0,
    )
    port = emulator.start(args.port)
    print(f"e.DO emulator on ws://127.0.0.1:{port} (Ctrl-C stops it)")
    try:
        threading.Event().wait()
    except KeyboardInterrupt:
        emulator.stop()


if __name__ == "__main__":
    main()
