"""An e.DO emulator for tests: a rosbridge v2 server over a real WebSocket on 127.0.0.1.

It checks every MovementCommand against the edo_core_msgs field list and types, keeps the
machine state and joint positions, and answers with the documented ack sequences (FACTS §5).
Scenarios (constructor flags) reproduce what a robot does when things go wrong.
"""

from __future__ import annotations

import asyncio
import json
import threading
from dataclasses import dataclass, field
from typing import Any

import websockets

POSE = {"x": float, "y": float, "z": float, "a": float, "e": float, "r": float}
FIELDS: dict[str, Any] = {
    "move_command": int,
    "move_type": int,
    "ovr": int,
    "delay": int,
    "remote_tool": int,
    "cartesian_linear_speed": float,
    "target": {
        "data_type": int,
        "cartesian_data": {**POSE, "config_flags": str},
        "joints_mask": int,
        "joints_data": list,
    },
    "via": {
        "data_type": int,
        "cartesian_data": {**POSE, "config_flags": str},
        "joints_mask": int,
        "joints_data": list,
    },
    "tool": POSE,
    "frame": POSE,
    "payload": {k: float for k in ("mass", "x", "y", "z", "xx", "yy", "zz", "xy", "xz", "yz")},
}


def check_fields(
    message: dict[str, Any], spec: dict[str, Any] = FIELDS, path: str = ""
) -> list[str]:
    problems = []
    if set(message) != set(spec):
        problems.append(f"{path or 'MovementCommand'}: fields {sorted(message)} != {sorted(spec)}")
    for key, kind in spec.items():
        value = message.get(key)
        if isinstance(kind, dict):
            if not isinstance(value, dict):
                problems.append(f"{path}{key}: not a message")
            else:
                problems += check_fields(value, kind, f"{path}{key}.")
        elif kind is float and not isinstance(value, (int, float)):
            problems.append(f"{path}{key}: not a number")
        elif kind is int and (not isinstance(value, int) or isinstance(value, bool)):
            problems.append(f"{path}{key}: not an integer")
        elif kind in (str, list) and not isinstance(value, kind):
            problems.append(f"{path}{key}: not a {kind.__name__}")
    return problems


@dataclass
class Emulator:
    """Scenario flags: see the test module."""

    state: int = 2
    opcode: int = 0
    reject: bool = False
    error_code: int | None = None
    buffer_full_after: int | None = None
    brake_after: int | None = None
    pause_replies: bool = False
    drop_after: int | None = None
    move_time: float = 0.005
    received: list[dict[str, Any]] = field(default_factory=list)
    moves: list[dict[str, Any]] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)
    joints: list[float] = field(default_factory=lambda: [0.0] * 7)
    connections: int = 0

    def start(self) -> int:
        self.loop = asyncio.new_event_loop()
        ready = threading.Event()
        self.thread = threading.Thread(target=self._serve, args=(ready,), daemon=True)
        self.thread.start()
        ready.wait(10)
        return self.port

    def _serve(self, ready: threading.Event) -> None:
        asyncio.set_event_loop(self.loop)

        async def main() -> None:
            self.server = await websockets.serve(self._client, "127.0.0.1", 0)
            self.port = self.server.sockets[0].getsockname()[1]
            ready.set()
            await self.server.wait_closed()

        self.loop.run_until_complete(main())

    def stop(self) -> None:
        self.loop.call_soon_threadsafe(self.server.close)
        self.thread.join(timeout=5)

    async def _client(self, socket: Any) -> None:
        self.connections += 1
        subscribed: set[str] = set()
        outstanding = 0

        async def send(topic: str, msg: dict[str, Any]) -> None:
            if topic in subscribed:
                await socket.send(json.dumps({"op": "publish", "topic": topic, "msg": msg}))

        async def ack(kind: int, data: int) -> None:
            await send("/machine_movement_ack", {"type": kind, "data": data})

        try:
            async for text in socket:
                frame = json.loads(text)
                self.received.append(frame)
                op = frame.get("op")
                if op == "subscribe":
                    subscribed.add(frame["topic"])
                    if frame["topic"] == "/machine_state":
                        await send(
                            "/machine_state", {"current_state": self.state, "opcode": self.opcode}
                        )
                elif op == "publish" and frame["topic"] in (
                    "/bridge_init",
                    "/bridge_jnt_reset",
                    "/bridge_jnt_calib",
                ):
                    step = {"/bridge_init": 1, "/bridge_jnt_reset": 1, "/bridge_jnt_calib": 2}[
                        frame["topic"]
                    ]
                    self.state = step
                    await send(
                        "/machine_state", {"current_state": self.state, "opcode": self.opcode}
                    )
                elif op == "publish" and frame["topic"] == "/bridge_move":
                    msg = frame["msg"]
                    self.problems += check_fields(msg)
                    if msg["move_command"] == 67:  # cancel
                        await ack(0, 0)
                        await ack(2, 60)
                        outstanding = 0
                        continue
                    if self.state not in (2, 3):
                        continue  # ignored: no ack (FACTS §5.1)
                    self.moves.append(msg)
                    n = len(self.moves)
                    if self.drop_after is not None and n > self.drop_after:
                        await socket.close()
                        return
                    if self.brake_after is not None and n > self.brake_after:
                        self.state, self.opcode = 6, 64
                        await send("/machine_state", {"current_state": 6, "opcode": 64})
                        continue
                    if self.reject:
                        await ack(-2, 0)
                        continue
                    outstanding += 1
                    if self.buffer_full_after is not None and n > self.buffer_full_after:
                        await ack(0, 0)
                        await ack(2, 100)
                        await ack(-3, 0)
                        continue
                    await ack(0, 0)
                    if self.error_code is not None:
                        await ack(-1, self.error_code)
                        continue
                    await asyncio.sleep(self.move_time)
                    if self.pause_replies:
                        await ack(2, 40)
                        await ack(2, 50)
                    mask, data = msg["target"]["joints_mask"], msg["target"]["joints_data"]
                    for j in range(7):
                        if mask & (1 << j) and j < len(data):
                            self.joints[j] = data[j]
                    await ack(2, 11)
                    outstanding -= 1
        except websockets.ConnectionClosed:
            return
