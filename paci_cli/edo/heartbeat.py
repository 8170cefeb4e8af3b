"""The robot's opt-in watchdog (FACTS §6): it brakes if paci stops beating for 1 s."""

from __future__ import annotations

import threading

from paci_cli.edo import protocol as p
from paci_cli.edo.transport import Transport


class Heartbeat:
    """Arms ``tablet_HB_start``, beats ``tablet_HB`` every ``period`` [s], disarms on exit."""

    def __init__(self, transport: Transport, period: float = 0.3) -> None:
        if not 0 < period < 1.0:
            raise ValueError("the heartbeat period must be below the robot's 1 s window")
        self.transport = transport
        self.period = period
        self.stop_event = threading.Event()
        self.thread = threading.Thread(target=self._beat, name="paci-edo-heartbeat", daemon=True)

    def __enter__(self) -> Heartbeat:
        self.transport.publish(p.T_HB_START, {"data": True})
        self.thread.start()  # beats at once, then every period
        return self

    def _beat(self) -> None:
        while True:
            if self.transport.connected:
                self.transport.publish(p.T_HB, {"data": 1})
            if self.stop_event.wait(self.period):
                return

    def __exit__(self, *exc: object) -> None:
        self.stop_event.set()
        self.thread.join(timeout=2.0)
        if self.transport.connected:
            self.transport.publish(p.T_HB_START, {"data": False})
