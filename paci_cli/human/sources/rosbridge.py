"""The ``rosbridge`` source: a live skeleton topic, ``rosbridge://HOST:PORT/TOPIC``.

A :class:`LiveSensor` subscribes with roslibpy; every message becomes a frame of the people on
the scene (through the sensing map) and a new sample. The loop runs on the wall clock
(``realtime``). The age of each message (arrival on this machine minus the tracker's stamp) is
measured; a silent source (no message for ``stale_after``), a message older than that, a
tracked person's part not refreshed for that long, or a lost connection is a sensor fault. A
person who leaves (marker DELETE, or no longer in a message) is not. Everything received is
kept as trace rows (the run directory's ``received.csv``) with the ages (``sensing.json``).
"""

from __future__ import annotations

import contextlib
import math
import threading
import time
from collections.abc import Callable
from typing import Any
from urllib.parse import urlsplit

import numpy as np

from paci_cli.errors import Diagnostic, UserError
from paci_cli.human.sensor import EMPTY, SensorReading
from paci_cli.human.sources.mapping import SensingMap
from paci_cli.human.sources.people import PeopleTracker, Row
from paci_cli.human.trace import PERSON_SEPARATOR
from paci_cli.kin.collision import CapsuleSet

SCHEME = "rosbridge://"
DEFAULT_PORT = 9090
LIVE_STALE_AFTER = 0.5
"""A live source silent this long is a sensor fault when ``--stale-after`` is not given [s]."""
CONNECT_TIMEOUT = 10.0
"""How long to wait for the connection and for the first message [s]."""
MAX_RECEIVED = 500_000
"""Most rows kept of what was received (older rows are dropped from the record beyond it)."""
ROS_TYPE = {
    "marker_array": "visualization_msgs/MarkerArray",
    "pose_array": "geometry_msgs/PoseArray",
    "tf": "tf2_msgs/TFMessage",
}


def parse_url(text: str) -> tuple[str, int, str]:
    """(host, port, topic) of ``rosbridge://HOST[:PORT]/TOPIC``.

    Raises:
        UserError: not such a URL.
    """
    parts = urlsplit(text)
    try:
        port = parts.port or DEFAULT_PORT
    except ValueError:
        port = -1
    topic = parts.path
    if parts.scheme != "rosbridge" or not parts.hostname or port <= 0 or len(topic) < 2:
        message = f"{text!r} is not rosbridge://HOST:PORT/TOPIC"
        raise UserError(
            message,
            [
                Diagnostic(
                    "--human",
                    0,
                    0,
                    "source",
                    message,
                    "e.g. rosbridge://127.0.0.1:9090/body_tracking_data",
                )
            ],
        )
    return parts.hostname, port, topic


class LiveSensor:
    """The latest frame of a live topic, as a :class:`~paci_cli.human.sensor.Sensor`.

    Args:
        mapping: the sensing map.
        stale_after: the fault limit [s] (silence, message age, a part not refreshed).
        noise: bound of the tracker's position error [m] (the map's ``noise``).
        clock: wall-clock seconds (tests may pass another).
    """

    realtime = True
    """The loop paces itself by the wall clock with this sensor."""

    def __init__(
        self,
        mapping: SensingMap,
        stale_after: float,
        noise: float = 0.0,
        clock: Callable[[], float] = time.time,
    ) -> None:
        self.mapping = mapping
        self.stale_after = stale_after
        self.noise = noise
        self.clock = clock
        self.tracker = PeopleTracker(mapping)
        self.lock = threading.Lock()
        self.arrived = threading.Condition(self.lock)
        self.count = 0
        self.last_arrival = math.nan
        self.last_stamp = 0.0
        self.parts: dict[str, tuple[tuple[float, ...], float, float]] = {}
        """Part → (coords [m], radius [m], arrival [s]) of the people on the scene."""
        self.rows: list[Row] = []
        self.ages: list[float] = []
        self.problem: str | None = None
        self._reading = SensorReading(-1, 0.0, (), EMPTY, None)
        self._built = -1
        self._offset: float | None = None
        self._close: Callable[[], None] = lambda: None

    # -- the subscriber side (roslibpy's thread) ----------------------------------------
    def receive(self, message: dict[str, Any]) -> None:
        """Take one message (called by the subscription, or by tests)."""
        from paci_cli.human.sources.messages import PARSERS, MessageError
        from paci_cli.human.sources.people import FrameProblem, fallback_stamp

        arrival = self.clock()
        with self.lock:
            try:
                frame = PARSERS[self.mapping.message or "marker_array"](message, self.mapping)
                stamp, self._offset = fallback_stamp(frame, arrival, self._offset)
                rows = self.tracker.update(frame, stamp)
            except (MessageError, FrameProblem) as exc:
                self.problem = f"message {self.count + 1}: {exc}"
                self.arrived.notify_all()
                return
            self.count += 1
            self.last_arrival = arrival
            self.last_stamp = stamp
            self.ages.append(arrival - stamp)
            for _t, name, coords, radius, event in rows:
                if event == "leave":
                    self.parts.pop(name, None)
                else:
                    self.parts[name] = (coords, radius, arrival)
            if len(self.rows) < MAX_RECEIVED:
                self.rows += rows
            self.arrived.notify_all()

    def closed(self) -> None:
        """The connection was lost (a fault from now on)."""
        with self.lock:
            if self.problem is None:
                self.problem = "the rosbridge connection closed"
            self.arrived.notify_all()

    # -- the loop side -----------------------------------------------------------------
    def wait_first(self, timeout: float) -> bool:
        """Wait until the first message arrived [s]; False on timeout or a problem."""
        with self.arrived:
            self.arrived.wait_for(lambda: self.count > 0 or self.problem is not None, timeout)
            return self.count > 0 and self.problem is None

    def read(self, t: float) -> SensorReading:
        """The latest frame at wall-clock now (``t`` is the loop's time; unused)."""
        now = self.clock()
        with self.lock:
            if self._built != self.count:
                names = tuple(self.parts)
                if names:
                    values = list(self.parts.values())
                    coords = np.array([v[0] for v in values])
                    capsules = CapsuleSet(
                        coords[:, :3], coords[:, 3:], np.array([v[1] for v in values])
                    )
                else:
                    capsules = EMPTY
                stamp = self.last_stamp - (self.tracker.origin or 0.0)
                self._reading = SensorReading(self.count - 1, stamp, names, capsules, None)
                self._built = self.count
            fault = self._fault(now)
            reading = self._reading
        return reading._replace(fault=fault) if fault is not None else reading

    def _fault(self, now: float) -> str | None:
        limit = self.stale_after
        if self.problem is not None:
            return self.problem
        if self.count == 0:
            return "no message received"
        silent = now - self.last_arrival
        if silent > limit:
            return f"source silent for {silent:.2f} s (limit {limit:g} s)"
        if self.ages and self.ages[-1] > limit:
            return f"message age {self.ages[-1]:.2f} s above {limit:g} s"
        for name, (_, _, arrival) in self.parts.items():
            if now - arrival > limit:
                return f"part '{name}' not refreshed for {now - arrival:.2f} s"
        return None

    def people(self) -> list[str]:
        """The people on the scene now."""
        with self.lock:
            return sorted({n.split(PERSON_SEPARATOR, 1)[0] for n in self.parts})

    def diagnostics(self) -> dict[str, Any]:
        """Messages, message ages [s] (median, max), for the run directory's sensing.json."""
        with self.lock:
            ages = sorted(self.ages)
        return {
            "messages": len(ages),
            "age_median": round(ages[len(ages) // 2], 6) if ages else None,
            "age_max": round(ages[-1], 6) if ages else None,
            "stale_after": self.stale_after,
            "problem": self.problem,
        }

    def close(self) -> None:
        """Unsubscribe and disconnect."""
        self._close()


def connect(
    host: str, port: int, topic: str, sensor: LiveSensor, timeout: float = CONNECT_TIMEOUT
) -> None:
    """Subscribe ``sensor`` to ``topic`` on rosbridge; wait for its first message.

    Raises:
        UserError: no connection, or no message within ``timeout`` [s].
    """
    import roslibpy

    where = f"rosbridge://{host}:{port}{topic}"
    ros = roslibpy.Ros(host=host, port=port)
    ros.on("close", lambda *_: sensor.closed())
    try:
        ros.run(timeout=timeout)
    except Exception as exc:
        message = f"cannot connect to {where} ({exc})"
        raise UserError(message, [Diagnostic("--human", 0, 0, "source", message)]) from None
    with contextlib.suppress(Exception):
        ros.factory.stopTrying()  # a lost tracker is a fault, not a silent reconnect
    kind = ROS_TYPE[sensor.mapping.message or "marker_array"]
    subscription = roslibpy.Topic(ros, topic, kind, throttle_rate=0, reconnect_on_close=False)
    subscription.subscribe(sensor.receive)

    def close() -> None:
        with contextlib.suppress(Exception):
            subscription.unsubscribe()
        with contextlib.suppress(Exception):
            if ros.is_connected:
                ros.close()

    sensor._close = close
    if not sensor.wait_first(timeout):
        close()
        message = f"no valid message on {where} within {timeout:g} s" + (
            f" ({sensor.problem})" if sensor.problem else ""
        )
        raise UserError(message, [Diagnostic("--human", 0, 0, "source", message)])


class RosbridgeSource:
    """A live rosbridge topic of skeleton messages: rosbridge://HOST:PORT/TOPIC (wall clock)."""

    needs_map = True
    live = True

    def claims(self, text: str) -> bool:
        """``rosbridge://…``."""
        return text.startswith(SCHEME)

    def open(self, text: str, mapping: SensingMap | None, stale_after: float | None) -> Any:
        """Connect, subscribe and wait for the first message."""
        from paci_cli.human.sources.base import OpenedSource

        if mapping is None:
            raise ValueError("the rosbridge source needs a map")
        host, port, topic = parse_url(text)
        limit = stale_after if stale_after is not None else LIVE_STALE_AFTER
        sensor = LiveSensor(mapping, limit, noise=mapping.noise)
        connect(host, port, topic, sensor)
        return OpenedSource("rosbridge", text, sensor=sensor, details={"topic": topic})


SOURCE = RosbridgeSource()
