"""The acknowledged e.DO client: machine state, joint feedback and the ack accounting.

Acks carry no command id (FACTS §5), so they are matched by order: a "received" {0, ·} belongs
to the oldest move sent and not yet received; a completion {2, 10|11|13} to the oldest move
received and not yet executed. Everything else completes nothing: pause/resume/cancel replies
(40, 50, 60), a move dropped by a cancel (20) when no cancel is outstanding (a late reply),
jog and flush codes (0, 1), "need data" {1, 12} and a completion with no move outstanding (a
duplicate). A dropped-because-the-buffer-is-full {2, 100}, {−3, ·}, {−2, ·} and {−1, code} end
the session. Every ack is handled where it arrives, so a wait only watches the outcome.
"""

from __future__ import annotations

import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, NamedTuple

from paci_cli.edo import protocol as p
from paci_cli.edo.transport import Transport


class Ack(NamedTuple):
    """A MovementFeedback: type and data (FACTS §5)."""

    type: int
    data: int


@dataclass(frozen=True)
class EdoOptions:
    """Tunables of the e.DO client.

    Attributes:
        received_timeout: a move gets its "received" ack within this [s] (a braked or
            uncalibrated e.DO ignores moves without an answer).
        executed_margin: a move's completion is due within twice its expected time at its
            override, counted from when it could start, plus this [s].
        state_timeout: the machine state (published every 0.1 s) must arrive within this [s].
        window: moves in flight at most (the robot buffers five).
        init_timeout: each init step must reach the state it leads to within this [s].
    """

    received_timeout: float = 2.0
    executed_margin: float = 5.0
    state_timeout: float = 3.0
    window: int = 3
    init_timeout: float = 30.0

    def __post_init__(self) -> None:
        if not 1 <= self.window <= 5:
            raise ValueError("window must be 1..5 (the e.DO buffers five moves)")
        for name in ("received_timeout", "executed_margin", "state_timeout", "init_timeout"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be positive [s]")


@dataclass
class Move:
    """A move sent and not yet executed."""

    expected: float
    """Time it should take at its override [s]."""
    sent_at: float
    received: bool = False
    started_at: float | None = None
    """When it became the oldest move in flight (it can then start) [s]."""


@dataclass
class Feedback:
    """The latest joint state (``/usb_jnt_state``).

    Attributes:
        positions: J1–J6 [deg] and the gripper [mm] when present.
        received_at: monotonic time of arrival [s] (the message has no stamp).
        count: messages received so far.
    """

    positions: tuple[float, ...] = ()
    received_at: float = float("-inf")
    count: int = 0


@dataclass
class EdoClient:
    """Sends acknowledged commands to an e.DO through a :class:`Transport`."""

    transport: Transport
    options: EdoOptions = field(default_factory=EdoOptions)
    clock: Callable[[], float] = time.monotonic

    def __post_init__(self) -> None:
        self.lock = threading.Condition()
        self.state: tuple[int, int] | None = None
        self.state_count = 0
        self.state_at = float("-inf")
        self.lost = False
        self.failure: str | None = None
        self.pending: deque[Move] = deque()
        self.cancelling = False
        self.cancel_done = False
        self.completed = 0
        self.completed_at_state = 0
        """``state_count`` when the last completion arrived."""
        self.ignored: list[Ack] = []
        """Acks that completed nothing (replies, late drops, duplicates), for diagnostics."""
        self.feedback = Feedback()
        self.timeline: list[tuple[str, float]] = []
        """(``ack`` or ``publish``, monotonic time [s]) of every move ack and publish."""

    # -- incoming ----------------------------------------------------------------------
    def _message(self, topic: str, message: dict[str, Any]) -> None:
        now = self.clock()
        with self.lock:
            if topic == p.T_STATE:
                self.state = (int(message.get("current_state", -1)), int(message.get("opcode", 0)))
                self.state_count += 1
                self.state_at = now
            elif topic == p.T_ACK:
                self.timeline.append(("ack", now))
                self._ack(Ack(int(message.get("type", 0)), int(message.get("data", 0))), now)
            elif topic == p.T_JOINTS:
                joints = message.get("joints") or []
                self.feedback = Feedback(
                    tuple(float(j.get("position", 0.0)) for j in joints),
                    now,
                    self.feedback.count + 1,
                )
            self.lock.notify_all()

    def _fail(self, reason: str) -> None:
        if self.failure is None:
            self.failure = reason

    def _ack(self, ack: Ack, now: float) -> None:
        unreceived = next((m for m in self.pending if not m.received), None)
        if ack.type == p.RECEIVED:
            if unreceived is not None:
                unreceived.received = True
            elif not self.cancelling:
                self.ignored.append(ack)  # the cancel's own receipt, or a stray
        elif ack.type == p.EXECUTED:
            if ack.data in p.MOVE_DONE:
                head = self.pending[0] if self.pending else None
                if head is not None and head.received and not self.cancelling:
                    self.pending.popleft()
                    self.completed += 1
                    self.completed_at_state = self.state_count
                    if self.pending:
                        self.pending[0].started_at = now
                else:
                    self.ignored.append(ack)  # a duplicate, or a move the cancel flushes
            elif ack.data == p.DROPPED_BUFFER_FULL:
                self._fail("the robot dropped a move (its buffer is full)")
            elif ack.data == p.CANCEL_DONE and self.cancelling:
                self.cancelling, self.cancel_done = False, True
                self.pending.clear()
            else:
                self.ignored.append(ack)  # 20 late cancel drop, 40/50 pause/resume, 0/1 jog
        elif ack.type == p.FAILED:
            detail = p.ORL_ERRORS.get(ack.data, f"code {ack.data}")
            self._fail(f"the robot failed the move: {detail}")
        elif ack.type == p.REJECTED:
            self._fail("the robot rejected the move (invalid command or type)")
        elif ack.type == p.BUFFER_FULL:
            self._fail("the robot refused the move (buffer full)")
        else:
            self.ignored.append(ack)  # 1 "need data": the next point is already on its way

    def _closed(self) -> None:
        with self.lock:
            self.lost = True
            self.lock.notify_all()

    # -- state -------------------------------------------------------------------------
    def problem(self) -> str | None:
        """Why motion must stop now, or ``None`` (call with the lock held or accept a race)."""
        if self.lost:
            return "the connection to the robot was lost"
        if self.failure is not None:
            return self.failure
        if self.state is not None:
            state, opcode = self.state
            if state in (p.MACHINE_ERROR, p.BRAKED) or opcode & p.HARD_STOP_BITS:
                bits = [
                    name
                    for bit, name in (
                        (p.BRAKE_ACTIVE, "brake active"),
                        (p.EMERGENCY_STOP, "emergency stop"),
                        (p.FENCE, "fence"),
                    )
                    if opcode & bit
                ]
                return f"the robot is {p.state_name(state)}" + (
                    f" ({', '.join(bits)})" if bits else ""
                )
            if state not in (p.CALIBRATED, p.MOVING, p.COMMAND):
                return f"the robot is {p.state_name(state)}"
        return None

    def raise_problem(self) -> None:
        """Raise :class:`EdoError` if motion must stop."""
        problem = self.problem()
        if problem is None:
            return
        if self.lost:
            hint = "moves already accepted may still run to their end (FACTS §6); check the robot"
        elif self.state is not None and self.state[0] in (p.NOT_CALIBRATED, p.INIT):
            hint = "run `paci send-edo --host H --init` (joint init, brake release, calibration)"
        elif self.state is not None and self.state[0] == p.MACHINE_ERROR:
            hint = "MACHINE_ERROR needs a restart of the robot"
        else:
            hint = "clear the cause on the robot (brakes, e-stop, error), then start again"
        raise p.EdoError(problem, hint)

    def connect(self, topics: tuple[str, ...] = (p.T_STATE, p.T_ACK)) -> None:
        """Connect and subscribe; wait for the first machine state."""
        self.transport.start(topics, self._message, self._closed)
        self.wait_for(lambda: self.state is not None, self.options.state_timeout, "no state")

    def require_ready(self) -> None:
        """Refuse anything but CALIBRATED (or MOVE) without a hard-stop bit."""
        self.wait_for(  # COMMAND (255) is transient: wait for the state after it
            lambda: self.state is not None and self.state[0] != p.COMMAND,
            self.options.state_timeout,
            "the robot stayed busy (COMMAND)",
        )
        with self.lock:
            self.raise_problem()
            if self.state is None or self.state[0] not in (p.CALIBRATED, p.MOVING):
                raise p.EdoError(
                    f"the robot is {p.state_name(self.state[0] if self.state else None)}, "
                    "not calibrated",
                    "run `paci send-edo --host H --init` first",
                )

    def wait_for(self, condition: Callable[[], bool], timeout: float, what: str) -> None:
        """Wait until ``condition()`` holds (lock held while it is evaluated) [s].

        Raises:
            EdoError: the timeout passed (message ``what``) or the link was lost.
        """
        deadline = self.clock() + timeout
        with self.lock:
            while not condition():
                if self.lost:
                    self.raise_problem()
                left = deadline - self.clock()
                if left <= 0:
                    hints = {"no state": "is the e.DO powered and its ROS nodes up?"}
                    message = "no /machine_state from the robot" if what == "no state" else what
                    raise p.EdoError(message, hints.get(what, "see the robot's tablet"))
                self.lock.wait(min(left, 0.05))

    # -- commands ----------------------------------------------------------------------
    def publish(self, topic: str, message: dict[str, Any]) -> None:
        """Publish, refusing while disconnected (roslibpy would replay it later)."""
        if self.lost or not self.transport.connected:
            with self.lock:
                self.lost = True
                self.raise_problem()
        if topic == p.T_MOVE:
            self.timeline.append(("publish", self.clock()))
        self.transport.publish(topic, message)

    def send_move(self, message: dict[str, Any], expected: float) -> Move:
        """Publish one move without waiting; it joins the moves in flight."""
        with self.lock:
            self.raise_problem()
            move = Move(expected, self.clock())
            if not self.pending:
                move.started_at = move.sent_at
            self.pending.append(move)
        try:
            self.publish(p.T_MOVE, message)
        except BaseException:
            with self.lock:
                if move in self.pending:
                    self.pending.remove(move)
            raise
        return move

    def overdue(self) -> str | None:
        """A move that missed its "received" or its completion deadline, or ``None``."""
        now = self.clock()
        with self.lock:
            for move in self.pending:
                if not move.received and now - move.sent_at > self.options.received_timeout:
                    return (
                        "no acknowledgement of a move in time (an uncalibrated or braked e.DO "
                        "ignores moves without answering)"
                    )
            head = self.pending[0] if self.pending else None
            if head is not None and head.started_at is not None:
                due = head.started_at + 2 * head.expected + self.options.executed_margin
                if now > due:
                    return "a move's completion did not come in time"
        return None

    def move(self, message: dict[str, Any], expected: float) -> None:
        """Send one move, wait for its "received", keep at most ``window`` in flight."""
        move = self.send_move(message, expected)
        self._wait_until(lambda: move.received)
        self._wait_until(lambda: len(self.pending) < self.options.window)

    def finish(self) -> None:
        """Wait until every move sent has been executed and the robot says it is idle.

        Idle is a CALIBRATED state received after the last completion: the robot reports
        MOVE while anything is buffered, so a stray or duplicated completion ack cannot make
        a move that is still running look finished.
        """
        self._wait_until(
            lambda: (
                not self.pending
                and self.state is not None
                and self.state[0] == p.CALIBRATED
                and self.state_count > self.completed_at_state
            )
        )

    def _wait_until(self, condition: Callable[[], bool]) -> None:
        with self.lock:
            while not condition():
                self.raise_problem()
                reason = self._overdue_locked()
                if reason is not None:
                    raise p.EdoError(reason, "see the robot's tablet for its state")
                self.lock.wait(0.05)
            self.raise_problem()

    def _overdue_locked(self) -> str | None:
        self.lock.release()
        try:
            return self.overdue()
        finally:
            self.lock.acquire()

    def cancel(self, timeout: float = 1.0) -> bool:
        """Send a cancel (empties the robot's queue) and wait for "cancel done" [s].

        Returns:
            True when the robot confirmed the cancel (a braked e.DO ignores it).
        """
        if self.lost or not self.transport.connected:
            return False
        with self.lock:
            self.cancelling, self.cancel_done = True, False
        try:
            self.transport.publish(p.T_MOVE, p.movement_command(p.CANCEL))
        except Exception:
            return False
        deadline = self.clock() + timeout
        with self.lock:
            while not self.cancel_done:
                left = deadline - self.clock()
                if left <= 0 or self.lost:
                    self.cancelling = False
                    return False
                self.lock.wait(min(left, 0.05))
            return True

    def close(self) -> None:
        """Disconnect."""
        self.transport.close()
