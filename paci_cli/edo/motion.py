"""The emulated arm's motion: buffered moves along their targets, jogs (eDO_core 3.2.0).

Moves run along the queued targets in the norm max_j |Δq_j| / v_j (every joint reaches its
speed limit v_j in 0.5 s at 100 %): at speed ``ovr`` and acceleration ``2 ovr²`` [1/s²] of the
head move, blended through fly moves (delay 255), decelerating to stop at the first move that
stops (delay 0) or dwells (1–254 s), or at the last one queued. A jog sends each joint with a
value beyond ±0.01 towards its stroke end (0.1° short) at the smallest value's override (≤ 50 %)
and ends 0.15 s after its last refresh.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Any

from paci_cli.edo import protocol as p

#: Speed [deg/s, mm/s] limits: robots/edo/model.py (FACTS §1.4); the gripper's is assumed.
SPEED = (22.8, 22.8, 22.8, 33.6, 33.6, 33.6, 40.0)
STROKE = (179.0, 99.0, 99.0, 179.0, 103.5, 179.0)
GRIPPER_STROKE = (-10.0, 81.0)
BUFFER = 5
JOG_TIMEOUT = 0.15


@dataclass
class Queued:
    """A move the arm has accepted: its target (7 axes), delay and override [%]."""

    target: list[float]
    delay: int
    ovr: int


class Motion:
    """The arm: joints [deg, mm], their velocities and what it has been told to do."""

    def __init__(self, joints: list[float]) -> None:
        self.joints = list(joints)
        self.velocity = [0.0] * 7
        self.queue: deque[Queued] = deque()
        self.speed = 0.0
        self.dwell_until: float | None = None
        self.jog: tuple[tuple[float, ...], float, float] | None = None  # values, ovr, until

    @property
    def busy(self) -> bool:
        """A move is queued or dwelling."""
        return bool(self.queue) or self.dwell_until is not None

    def halt(self) -> int:
        """Stop at once (brakes, cancel); return how many queued moves were dropped."""
        dropped = len(self.queue)
        self.queue.clear()
        self.jog, self.dwell_until = None, None
        self.speed, self.velocity = 0.0, [0.0] * 7
        return dropped

    def target(self, msg: dict[str, Any]) -> list[float] | None:
        """The 7-axis target of a joint move (unmasked axes keep theirs), ``None`` if invalid.

        A value up to 0.2° beyond a stroke end is clamped to it (CORE ``moveTrjntFn``).
        """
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

    @staticmethod
    def _norm(a: list[float], b: list[float]) -> float:
        return max(abs(y - x) / v for x, y, v in zip(a, b, SPEED, strict=True))

    def step(self, now: float, dt: float) -> list[tuple[int, int]]:
        """Advance ``dt`` [s]; return the acks of the moves that ended."""
        if self.jog is not None:
            self._jog_step(now, dt)
            return []
        if self.dwell_until is not None:
            if now < self.dwell_until:
                return []
            self.dwell_until = None
            self.queue.popleft()
            return [(p.EXECUTED, 13)]
        if not self.queue:
            self.velocity = [0.0] * 7
            return []
        acks: list[tuple[int, int]] = []
        ovr = self.queue[0].ovr / 100.0
        accel = 2.0 * ovr * ovr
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
            acks.append((p.EXECUTED, 11))
            if move.delay != p.FLY or not self.queue:
                speed = 0.0
                break
        self.speed = speed
        self.velocity = [(b - a) / dt for a, b in zip(start, self.joints, strict=True)]
        return acks

    def start_jog(self, values: tuple[float, ...], now: float) -> None:
        """A jog message: start, refresh, or (with other values) stop the arm and restart."""
        moving = [abs(v) for v in values if abs(v) > 0.01]
        ovr = min(0.5, min(moving) / 100.0) if moving else 0.0
        if self.jog is not None and self.jog[0] != values:
            self.velocity = [0.0] * 7  # a different refresh stops the arm at once
        self.jog = (values, ovr, now + JOG_TIMEOUT)

    def jog_ended(self, now: float) -> bool:
        """True once a jog has gone without a refresh for 0.15 s (it is then over)."""
        if self.jog is not None and now > self.jog[2]:
            self.jog = None
            self.velocity = [0.0] * 7
            return True
        return False

    def _jog_step(self, now: float, dt: float) -> None:
        assert self.jog is not None
        values, ovr, _ = self.jog
        for j, v in enumerate(values[:6]):
            if abs(v) > 0.01:
                end = math.copysign(STROKE[j] - 0.1, v)
                step = math.copysign(min(SPEED[j] * ovr * dt, abs(end - self.joints[j])), v)
                self.joints[j] += step
                self.velocity[j] = step / dt
