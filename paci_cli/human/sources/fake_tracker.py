"""A fake body tracker speaking rosbridge on 127.0.0.1: replays a bag's skeleton topic live.

A real WebSocket server (``websockets``) that answers rosbridge v2 ``subscribe`` ops by
publishing the bag's messages at their recorded spacing, each re-stamped with the wall clock of
its sending (as a live tracker would stamp it). Scenarios for tests: go silent after some time
(``silent_after``), or drop person ids from some time on (``drop``: they leave). Run it by hand
with ``python -m paci_cli.human.sources.fake_tracker BAG --port 9090``.
"""

from __future__ import annotations

import asyncio
import contextlib
import dataclasses
import json
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


def to_json(message: Any) -> Any:
    """A decoded ``rosbags`` message as rosbridge JSON (dictionaries, lists, numbers)."""
    if dataclasses.is_dataclass(message) and not isinstance(message, type):
        return {f.name: to_json(getattr(message, f.name)) for f in dataclasses.fields(message)}
    if hasattr(message, "tolist"):
        return message.tolist()
    if isinstance(message, list | tuple):
        return [to_json(m) for m in message]
    return message


def bag_messages(path: Path, topic: str | None = None) -> tuple[str, str, list[tuple[float, Any]]]:
    """(topic, ROS type, [(receive time from the first [s], JSON message)]) of a bag's topic."""
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    from paci_cli.human.sources.messages import message_kind

    out: list[tuple[float, Any]] = []
    with AnyReader([path], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as reader:
        connections = [
            c
            for c in reader.connections
            if (c.topic == topic if topic else message_kind(c.msgtype) is not None)
        ]
        first: int | None = None
        for connection, logtime, raw in reader.messages(connections=connections):
            first = logtime if first is None else first
            message = to_json(reader.deserialize(raw, connection.msgtype))
            out.append(((logtime - first) * 1e-9, message))
    return connections[0].topic, connections[0].msgtype.replace("/msg/", "/"), out


def _restamp(message: Any, stamp: float) -> Any:
    """The message with every header stamp set to ``stamp`` [s] (in place)."""
    sec = int(stamp)
    nanosec = round((stamp - sec) * 1e9)
    if isinstance(message, dict):
        for key, value in message.items():
            if key == "header" and isinstance(value, dict):
                value["stamp"] = {"sec": sec, "nanosec": nanosec}
            else:
                _restamp(value, stamp)
    elif isinstance(message, list):
        for item in message:
            _restamp(item, stamp)
    return message


def _drop_ids(message: Any, ids: set[int], stride: int) -> Any:
    if isinstance(message, dict) and isinstance(message.get("markers"), list):
        message["markers"] = [m for m in message["markers"] if m.get("id", 0) // stride not in ids]
    return message


@dataclass
class FakeTracker:
    """Serves ``messages`` on ``topic`` to every subscriber, paced by the wall clock.

    Attributes:
        topic: the topic name (``/body_tracking_data``).
        msgtype: its ROS type (``visualization_msgs/MarkerArray``).
        messages: (time from the start [s], JSON message) in order.
        silent_after: stop publishing (stay connected) after this time [s], or ``None``.
        drop: person id → time [s] from which its markers are left out (the person left).
        person_stride: marker ids per person.
        hold: after the last message, keep republishing it (a tracker that sees a still scene).
    """

    topic: str
    msgtype: str
    messages: list[tuple[float, Any]]
    silent_after: float | None = None
    drop: dict[int, float] = field(default_factory=dict)
    person_stride: int = 100
    hold: bool = True
    sent: int = 0
    started: threading.Event = field(default_factory=threading.Event)
    silenced: threading.Event = field(default_factory=threading.Event)

    def start(self, port: int = 0) -> int:
        """Serve on 127.0.0.1 (``port`` 0: a free one); return the port."""
        self.loop = asyncio.new_event_loop()
        ready = threading.Event()
        self.thread = threading.Thread(target=self._serve, args=(ready, port), daemon=True)
        self.thread.start()
        if not ready.wait(30):
            raise RuntimeError("the fake tracker did not start")
        return self.port

    def _serve(self, ready: threading.Event, port: int) -> None:
        import websockets

        asyncio.set_event_loop(self.loop)

        async def main() -> None:
            self.server = await websockets.serve(self._client, "127.0.0.1", port)
            self.port = int(self.server.sockets[0].getsockname()[1])
            ready.set()
            await self.server.wait_closed()

        self.loop.run_until_complete(main())

    async def _client(self, socket: Any) -> None:
        import websockets

        replay: asyncio.Task[None] | None = None
        try:
            async for text in socket:
                frame = json.loads(text)
                subscribe = frame.get("op") == "subscribe" and frame.get("topic") == self.topic
                if subscribe and replay is None:
                    replay = asyncio.ensure_future(self._replay(socket))
        except websockets.ConnectionClosed:
            pass
        finally:
            if replay is not None:
                replay.cancel()

    async def _replay(self, socket: Any) -> None:
        begin = time.time()
        self.started.set()
        period = (
            (self.messages[-1][0] - self.messages[0][0]) / max(1, len(self.messages) - 1)
            if len(self.messages) > 1
            else 0.1
        )
        k = 0
        while True:
            if k < len(self.messages):
                at, message = self.messages[k]
            elif self.hold and self.messages:
                at = self.messages[-1][0] + (k - len(self.messages) + 1) * period
                message = self.messages[-1][1]
            else:
                return
            delay = begin + at - time.time()
            if delay > 0:
                await asyncio.sleep(delay)
            if self.silent_after is not None and at >= self.silent_after:
                self.silenced.set()
                await asyncio.sleep(3600)
                return
            gone = {i for i, since in self.drop.items() if at >= since}
            payload = _restamp(json.loads(json.dumps(message)), time.time())
            payload = _drop_ids(payload, gone, self.person_stride)
            text = json.dumps({"op": "publish", "topic": self.topic, "msg": payload})
            await socket.send(text)
            self.sent += 1
            k += 1

    def stop(self) -> None:
        """Close the server and its connections."""

        def close() -> None:
            self.server.close()
            with contextlib.suppress(Exception):
                self.server.close_connections()  # type: ignore[attr-defined]

        self.loop.call_soon_threadsafe(close)
        self.thread.join(timeout=10)


def main() -> None:
    """Replay a bag's skeleton topic over rosbridge until Ctrl-C."""
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bag", type=Path)
    parser.add_argument("--topic", default=None)
    parser.add_argument("--port", type=int, default=9090)
    args = parser.parse_args()
    topic, msgtype, messages = bag_messages(args.bag, args.topic)
    tracker = FakeTracker(topic, msgtype, messages)
    port = tracker.start(args.port)
    print(f"fake tracker: rosbridge://127.0.0.1:{port}{topic} ({len(messages)} messages)")
    with contextlib.suppress(KeyboardInterrupt):
        tracker.thread.join()


if __name__ == "__main__":
    main()
