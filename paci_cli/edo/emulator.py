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
their defaults. Needs the ``websockets`` package (``pip install 'paci[emulator]'``).
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import math
import threading
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from paci_cli.edo import protocol as p

POSE = {k: float for k in ("x", "y", "z", "a", "e", "r")}
POINT: dict[str, Any] = {
    "data_type": int,
    "cartesian_data": {**POSE, "config_flags": str},
    "joints_mask": int,
    "joints_data": list,
}
MOVEMENT_COMMAND: dict[str, Any] = {
    "move_command": int,
    "move_type": int,
    "ovr": int,
    "delay": int,
    "remote_tool": int,
    "cartesian_linear_speed": float,
    "target": POINT,
    "via": POINT,
    "tool": POSE,
    "frame": POSE,
}
PAYLOAD = {k: float for k in ("mass", "x", "y", "z", "xx", "yy", "zz", "xy", "xz", "yz")}
SCHEMAS: dict[str, dict[str, Any]] = {
    "edo_core_msgs/JointInit": {"mode": int, "joints_mask": int, "reduction_factor": float},
    "edo_core_msgs/JointReset": {
        "joints_mask": int,
        "disengage_steps": int,
        "disengage_offset": float,
    },
    "edo_core_msgs/JointCalibration": {"joints_mask": int},
    "std_msgs/Bool": {"data": bool},
    "std_msgs/Int8": {"data": int},
}
#: Speed [deg/s, mm/s] and acceleration [deg/s², mm/s²] limits: robots/edo/model.py, gripper 40.
SPEED = (22.8, 22.8, 22.8, 33.6, 33.6, 33.6, 40.0)
ACCELERATION = (45.6, 45.6, 45.6, 67.2, 67.2, 67.2, 80.0)
STROKE = (179.0, 99.0, 99.0, 179.0, 103.5, 179.0)
GRIPPER_STROKE = (-10.0, 81.0)
UNCALIBRATED_FLAG = 1 << 7


def check_fields(message: Any, spec: dict[str, Any], path: str = "") -> list[str]:
    """Problems ROS 1 rosbridge would refuse: unknown fields and wrong types (missing is fine)."""
    if not isinstance(message, dict):
        return [f"{path or 'msg'}: not a message"]
    problems = [f"{path}{k}: no such field" for k in message if k not in spec]
    for key, kind in spec.items():
        if key not in message:
            continue
        value = message[key]
        if isinstance(kind, dict):
            problems += check_fields(value, kind, f"{path}{key}.")
        elif kind is float and (isinstance(value, bool) or not isinstance(value, (int, float))):
            problems.append(f"{path}{key}: not a number")
        elif kind is int and (isinstance(value, bool) or not isinstance(value, int)):
            problems.append(f"{path}{key}: not an integer")
        elif kind is bool and not isinstance(value, bool):
            problems.append(f"{path}{key}: not a bool")
        elif kind in (str, list) and not isinstance(value, kind):
            problems.append(f"{path}{key}: not a {kind.__name__}")
    return problems


def _with_defaults(message: dict[str, Any], spec: dict[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, kind in spec.items():
        if isinstance(kind, dict):
            out[key] = _with_defaults(message.get(key) or {}, kind)
        else:
            out[key] = message.get(key, kind())
    return out


@dataclass
class _Queued:
    target: list[float]
    delay: int
    ovr: int


@dataclass
class Emulator:
    """The emulated robot; ``start()`` serves it, ``stop()`` kills it (like a power cut).

    Attributes:
        state, opcode: the machine state to start in.
        payload_field: edo_core_msgs 3.1.2 or newer (MovementCommand has ``payload``).
        reject, error_code, buffer_full_after, brake_after, drop_after: scenarios: reject
            every move, fail each with an ORL code, refuse the n+1-th as buffer full, brake at
            the n+1-th, close the connection at the n+1-th.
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
        self.queue: deque[_Queued] = deque()
        self.speed = 0.0  # along the queued path, in fractions of full speed
        self.velocity = [0.0] * 7
        self.dwell_until: float | None = None
        self.jog: tuple[tuple[float, ...], float, float] | None = None  # values, ovr, until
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
    async def _motion(self) -> None:
        last = self.loop.time()
        while True:
            await asyncio.sleep(self.joint_period)
            now = self.loop.time()
            dt, last = min(now - last, 0.05), now
            if self.heartbeat_until is not None and now > self.heartbeat_until:
                self.heartbeat_until = None
                self._brake()
            if self.jog is not None:
                self._jog_step(now, dt)
            elif self.queue:
                await self._move_step(now, dt)
            if self.keep_trace:
                self.trace.append((now, list(self.joints)))
            flags = 0 if self.calibrated else UNCALIBRATED_FLAG
            joints = [
                {"position": q, "velocity": v, "current": 0.0, "commandFlag": flags, "R_jnt": 0.0}
                for q, v in zip(self.joints, self.velocity, strict=True)
            ]
            await self._send(p.T_JOINTS, {"joints_mask": p.MASK_ALL, "joints": joints})

    def _brake(self) -> None:
        self.queue.clear()
        self.jog = None
        self.speed, self.velocity = 0.0, [0.0] * 7
        self._set_state(p.BRAKED, self.opcode | p.BRAKE_ACTIVE)

    def _norm(self, a: list[float], b: list[float]) -> float:
        return max(abs(y - x) / v for x, y, v in zip(a, b, SPEED, strict=True))

    async def _move_step(self, now: float, dt: float) -> None:
        if self.dwell_until is not None:
            if now < self.dwell_until:
                return
            self.dwell_until = None
            self.queue.popleft()
            await self._ack(p.EXECUTED, 13)
            self._after_move()
            return
        head = self.queue[0]
        ovr = head.ovr / 100.0
        accel = 2.0 * ovr * ovr  # every joint reaches full speed in 0.5 s at 100 %
        remaining, here = 0.0, self.joints
        for move in self.queue:  # to the first stop along the blended moves
            remaining += self._norm(here, move.target)
            here = move.target
            if move.delay != p.FLY:
                break
        speed = min(self.speed + accel * dt, ovr, math.sqrt(2.0 * accel * remaining))
        advance = max(speed * dt, 1e-6)
        start = list(self.joints)
        while self.queue and advance > 0:
            move = self.queue[0]
            length = self._norm(self.joints, move.target)
            if length > advance:
                s = advance / length
                self.joints = [
                    x + s * (y - x) for x, y in zip(self.joints, move.target, strict=True)
                ]
                break
            advance -= length
            self.joints = list(move.target)
            if move.delay not in (p.FLY, p.STOP_AT_TARGET):
                self.dwell_until = now + move.delay
                speed = 0.0
                break
            self.queue.popleft()
            await self._ack(p.EXECUTED, 11)
            if move.delay != p.FLY or not self.queue:
                speed = 0.0
                break
        self.speed = speed
        self.velocity = [(b - a) / dt for a, b in zip(start, self.joints, strict=True)]
        self._after_move()

    def _after_move(self) -> None:
        if not self.queue and self.dwell_until is None and self.state == p.MOVING:
            self.velocity = [0.0] * 7
            self._set_state(p.CALIBRATED)
        self._notify()

    def _jog_step(self, now: float, dt: float) -> None:
        assert self.jog is not None
        values, ovr, until = self.jog
        if now > until:  # JogState: no refresh within 0.15 s
            self.jog = None
            self.velocity = [0.0] * 7
            self._set_state(p.CALIBRATED)
            return
        for j, v in enumerate(values[:6]):
            if abs(v) > 0.01:
                end = math.copysign(STROKE[j] - 0.1, v)
                step = math.copysign(min(SPEED[j] * ovr * dt, abs(end - self.joints[j])), v)
                self.joints[j] += step
                self.velocity[j] = step / dt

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
        msg = _with_defaults(frame["msg"], schema)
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
            self.joints = [0.0] * 6 + self.joints[6:]  # the zero is where the joints stand
            self._set_state(p.NOT_CALIBRATED, 0)
            await asyncio.sleep(self.state_period)
            self._set_state(p.CALIBRATED, 0)

    def _jog(self, msg: dict[str, Any]) -> None:
        if self.state not in (p.CALIBRATED, p.JOGGING) or msg["move_command"] != p.JOG:
            return  # a jog stop is not acted on; the timeout ends a jog
        values = tuple(float(v) for v in msg["target"]["joints_data"])
        moving = [abs(v) for v in values if abs(v) > 0.01]
        ovr = min(0.5, min(moving) / 100.0) if moving else 0.0
        until = self.loop.time() + 0.15
        if self.jog is not None and self.jog[0] != values:
            self.velocity = [0.0] * 7  # a different refresh stops the arm at once
        self.jog = (values, ovr, until)
        self._set_state(p.JOGGING)

    async def _move(self, socket: Any, msg: dict[str, Any]) -> None:
        command = msg["move_command"]
        if command == p.CANCEL:
            if self.state in (p.CALIBRATED, p.MOVING):
                await self._ack(p.RECEIVED, 0)
                for _ in range(max(0, len(self.queue) - 1)):
                    await self._ack(p.EXECUTED, p.DROPPED_BY_CANCEL)
                self.queue.clear()
                self.dwell_until = None
                self.speed, self.velocity = 0.0, [0.0] * 7
                await self._ack(p.EXECUTED, p.CANCEL_DONE)
                self._after_move()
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
        if buffer_full or len(self.queue) >= 5:
            await self._ack(p.EXECUTED, p.DROPPED_BUFFER_FULL)
            await self._ack(p.BUFFER_FULL, 0)
            return
        if self.error_code is not None:
            await self._ack(p.FAILED, self.error_code)
            return
        target = self._target(msg)
        if target is None:
            await self._ack(p.FAILED, -51)
            return
        self.queue.append(_Queued(target, msg["delay"], msg["ovr"] or 100))
        self._set_state(p.MOVING)
        if msg["delay"] == p.FLY and len(self.queue) < 3:
            await self._ack(p.NEED_DATA, 12)
        for kind, data in self.extra_acks.get(n, []):
            await self._ack(kind, data)

    def _target(self, msg: dict[str, Any]) -> list[float] | None:
        base = list(self.queue[-1].target) if self.queue else list(self.joints)
        mask, data = msg["target"]["joints_mask"], msg["target"]["joints_data"]
        for j in range(7):
            if mask & (1 << j):
                if j >= len(data):
                    return None
                low, high = GRIPPER_STROKE if j == 6 else (-STROKE[j], STROKE[j])
                value = float(data[j])
                if not low - 0.2 <= value <= high + 0.2:
                    return None
                base[j] = min(max(value, low), high)
        return base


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
