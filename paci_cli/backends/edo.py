"""The closed-loop e.DO backend: the online loop's commands streamed as short blended moves.

Why short moves and not jogs (docs/edo.md): an eDO_core jog sends each joint towards its
stroke end at a speed set by the smallest value, ignores moves while jogging and stops only
0.15 s after the last refresh, so it cannot follow a multi-joint path. Every ``period`` the
backend sends the loop's latest commanded configuration as a fly move (delay 255) at full
override, led by the commanded velocity times ``lead`` (else the robot trails the command by
its reaction time), keeping at most ``window`` moves in flight; the robot's controller blends
them and decelerates to stop at the latest target, so it follows the command closely, within
its own joint limits. The distance queries read the **measured** joints (``/usb_jnt_state``);
missing feedback or machine state, a state change (BRAKED, MACHINE_ERROR, an e-stop, brake or
fence bit), a refused or overdue move, a tracking error beyond ``tracking_limit`` or a lost
link is a fault: the backend cancels the robot's queue at once, sends nothing more, and the
loop's fail-safe ends the run (exit 4).
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from pathlib import Path
from typing import ClassVar

import numpy as np

from paci_cli.backends.base import BackendContext, JointFeedback
from paci_cli.edo import protocol as p
from paci_cli.edo.client import EdoClient, EdoOptions
from paci_cli.edo.heartbeat import Heartbeat
from paci_cli.edo.transport import Recorder, RoslibpyTransport, Transport
from paci_cli.kin.robot import FloatArray


def _number(
    options: Mapping[str, str], name: str, default: float, low: float, high: float
) -> float:
    text = options.get(name)
    if text is None:
        return default
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"{name}={text!r} is not a number") from None
    if not low <= value <= high:
        raise ValueError(f"{name}={text} is outside [{low:g}, {high:g}]")
    return value


class EdoBackend:
    """A Comau e.DO over rosbridge, closed loop: measured joints, faults end in fail-safe."""

    OPTIONS: ClassVar[dict[str, str]] = {
        "host": "the robot's address (e.DO: 10.42.0.49 wired, 192.168.12.1 Wi-Fi)",
        "port": "rosbridge port [9090]",
        "period": "time between two streamed moves [s] (0.1)",
        "window": "moves in flight at most (3; the robot buffers 5)",
        "lead": "each target leads the command by its velocity times this [s] (0.25)",
        "feedback_timeout": "joint feedback older than this is a fault [s] (0.25)",
        "state_timeout": "a machine state older than this is a fault [s] (0.5)",
        "tracking_limit": "commanded - measured beyond this on a joint is a fault [deg] (10)",
        "start_tolerance": "the robot must be this close to the plan's start [deg] (2)",
        "heartbeat": "arm the robot's watchdog, which brakes if paci stops [on|off] (on)",
        "record": "write the rosbridge frames (joint feedback counted, not written) here",
    }
    realtime = True

    def __init__(
        self,
        transport: Transport,
        context: BackendContext,
        period: float = 0.1,
        window: int = 3,
        lead: float = 0.25,
        feedback_timeout: float = 0.25,
        state_timeout: float = 0.5,
        tracking_limit: float = math.radians(10.0),
        start_tolerance: float = math.radians(2.0),
        heartbeat: bool = True,
        recorder: Recorder | None = None,
    ) -> None:
        self.transport = transport
        self.context = context
        self.client = EdoClient(transport, EdoOptions(window=window))
        self.period = period
        self.lead = lead
        self.feedback_timeout = feedback_timeout
        self.state_timeout = state_timeout
        self.tracking_limit = tracking_limit
        self.start_tolerance = start_tolerance
        self.use_heartbeat = heartbeat
        self.recorder = recorder
        self.velocity_deg = [math.degrees(v) for v in context.velocity_limits]
        self.heartbeat: Heartbeat | None = None
        self.reason: str | None = None
        self.sent_target: list[float] | None = None
        self.last_send = -math.inf
        self.commanded: FloatArray = np.zeros(len(context.joint_names))
        self.rows: list[str] = []
        self.started_at = 0.0
        self.moves_sent = 0
        self.cancelled = False
        self.running = False

    @classmethod
    def from_options(cls, options: Mapping[str, str], context: BackendContext) -> EdoBackend:
        """Create it from ``--host``/``--port`` and ``--backend-option`` values."""
        host = options.get("host")
        if not host:
            raise ValueError("give the robot's address: --host H")
        port = int(_number(options, "port", 9090, 1, 65535))
        beat = options.get("heartbeat", "on")
        if beat not in ("on", "off"):
            raise ValueError(f"heartbeat={beat!r}: on or off")
        record = Path(options["record"]) if options.get("record") else None
        recorder = Recorder(record, skip=(p.T_JOINTS,))
        return cls(
            RoslibpyTransport(host, port, recorder),
            context,
            period=_number(options, "period", 0.1, 0.02, 1.0),
            window=int(_number(options, "window", 3, 1, 5)),
            lead=_number(options, "lead", 0.25, 0.0, 1.0),
            feedback_timeout=_number(options, "feedback_timeout", 0.25, 0.02, 5.0),
            state_timeout=_number(options, "state_timeout", 0.5, 0.15, 5.0),
            tracking_limit=math.radians(_number(options, "tracking_limit", 10.0, 0.1, 90.0)),
            start_tolerance=math.radians(_number(options, "start_tolerance", 2.0, 0.01, 90.0)),
            heartbeat=beat == "on",
            recorder=recorder,
        )

    # -- lifecycle ---------------------------------------------------------------------
    def connect(self, q: FloatArray) -> None:
        """Connect; refuse a robot that is not calibrated, not ready or not at ``q`` [rad]."""
        self.client.connect((p.T_STATE, p.T_ACK, p.T_JOINTS))
        self.client.require_ready()
        self.client.wait_for(
            lambda: self.client.feedback.count > 0,
            self.client.options.state_timeout,
            "no joint feedback (/usb_jnt_state) from the robot",
        )
        measured = self.read_state()
        off = np.abs(measured - np.asarray(q, dtype=float))
        worst = int(np.argmax(off)) if len(off) else 0
        if len(off) and off[worst] > self.start_tolerance:
            raise p.EdoError(
                f"the robot is not at the plan's start: {self.context.joint_names[worst]} is "
                f"{math.degrees(measured[worst]):.1f} deg, the plan starts at "
                f"{math.degrees(float(q[worst])):.1f} deg",
                "move it there first (paci send-edo PLAN --segments 1 ends elsewhere; a jog "
                "from the tablet works), or raise --backend-option start_tolerance=DEG",
            )

    def start(self, q: FloatArray) -> None:
        """Arm the watchdog; the first target is where the robot stands."""
        if self.use_heartbeat:
            self.heartbeat = Heartbeat(self.transport).__enter__()
        self.sent_target = p.degrees(list(np.asarray(q, dtype=float)))
        self.commanded = np.asarray(q, dtype=float).copy()
        self.started_at = time.monotonic()
        self.running = True

    def close(self) -> None:
        """Let the last moves end, disarm the watchdog, disconnect, write ``robot.csv``.

        After a run that ended normally the robot is still a fraction of a second behind the
        last command: the backend waits (within the moves' deadlines) until it is idle.
        """
        try:
            if self.running and self.reason is None and self.transport.connected:
                final = False
                try:
                    # the blended targets led the command: end with a stop at the last one
                    target = p.degrees(list(self.commanded))
                    message = p.movement_command(p.MOVE, target, p.MASK_ARM, 0, 100)
                    self.client.send_move(message, expected=1.0)
                    final = True
                    self.client.finish()
                except p.EdoError as exc:
                    self.reason = str(exc)
                self._row(time.monotonic(), self.commanded, final)
            if self.heartbeat is not None:  # stops beating; disarms if the link is up
                self.heartbeat.__exit__(None, None, None)
        finally:
            self.client.close()
            if self.recorder is not None:
                self.recorder.save()
            self._write_rows()

    # -- feedback ----------------------------------------------------------------------
    def read_feedback(self) -> JointFeedback:
        """The measured joints [rad] (degrees on the wire), stamped on arrival."""
        feedback = self.client.feedback
        n = len(self.context.joint_names)
        if len(feedback.positions) < n:
            return JointFeedback(self.commanded.copy(), -math.inf, math.inf)
        q = np.radians(np.asarray(feedback.positions[:n], dtype=float))
        return JointFeedback(q, feedback.received_at, time.monotonic() - feedback.received_at)

    def read_state(self) -> FloatArray:
        """The measured joints [rad]."""
        return self.read_feedback().q

    def fault(self) -> str | None:
        """The first reason the run cannot go on; cancels the robot's queue when it appears."""
        if self.reason is not None:
            return self.reason
        now = time.monotonic()
        reason = self.client.problem() or self.client.overdue()
        if reason is None and now - self.client.state_at > self.state_timeout:
            reason = f"no machine state for {now - self.client.state_at:.2f} s"
        if reason is None:
            feedback = self.read_feedback()
            if feedback.age > self.feedback_timeout:
                reason = f"no joint feedback for {feedback.age:.2f} s"
            else:
                error = np.abs(self.commanded - feedback.q)
                worst = int(np.argmax(error))
                if error[worst] > self.tracking_limit:
                    reason = (
                        f"tracking error {math.degrees(error[worst]):.1f} deg on "
                        f"{self.context.joint_names[worst]}"
                    )
        if reason is not None:
            self.reason = reason
            self._cancel()
        return reason

    # -- commands ----------------------------------------------------------------------
    def write_command(self, q: FloatArray, qd: FloatArray) -> None:
        """Stream ``q`` [rad] as a blended move every ``period``; refuse speeds beyond limits."""
        q = np.asarray(q, dtype=float)
        self.commanded = q.copy()
        now = time.monotonic()
        sent = False
        if self.reason is None:
            limits = np.asarray(self.context.velocity_limits)
            if np.any(np.abs(qd) > limits * (1 + 1e-6) + 1e-9):
                j = int(np.argmax(np.abs(qd) / limits))
                self.reason = (
                    f"commanded speed {math.degrees(abs(qd[j])):.1f} deg/s on "
                    f"{self.context.joint_names[j]} beyond its limit"
                )
                self._cancel()
            elif now - self.last_send >= self.period - 1e-4:
                ahead = q + np.asarray(qd, dtype=float) * self.lead
                low, high = np.asarray(self.context.lower), np.asarray(self.context.upper)
                sent = self._send(np.clip(ahead, low, high), now)
        self._row(now, q, sent)

    def _send(self, q: FloatArray, now: float) -> bool:
        target = p.degrees(list(q))
        previous = self.sent_target or target
        delta = [b - a for a, b in zip(previous, target, strict=True)]
        if max(abs(d) for d in delta) < 0.01:
            return False
        with self.client.lock:
            in_flight = len(self.client.pending)
        if in_flight >= self.client.options.window:
            return False
        # full override: the robot's own limits bound the speed, and its look-ahead stops it at
        # the latest target; a low override would slow its acceleration with the square
        override = 100
        message = p.movement_command(p.MOVE, target, p.MASK_ARM, p.FLY, override)
        try:
            self.client.send_move(message, expected=self.period + 0.5)
        except p.EdoError as exc:
            self.reason = str(exc)
            return False
        self.sent_target, self.last_send = target, now
        self.moves_sent += 1
        return True

    def ready(self) -> bool:
        """Every move sent has been executed (the arm at its last target, the gripper done)."""
        with self.client.lock:
            return not self.client.pending

    def stop(self) -> None:
        """Cancel the robot's queue (it decelerates on its own) and send nothing more."""
        self._cancel()
        if self.reason is None:
            self.reason = "stopped"

    def _cancel(self) -> None:
        if not self.cancelled:
            self.cancelled = True
            self.client.cancel(timeout=0.5)

    def gripper(self, width: float) -> None:
        """Queue a gripper move to ``width`` [m]; it runs after the arm moves before it."""
        if self.reason is not None:
            return
        data = [0.0] * 6 + [round(width * 1000.0, 3)]
        message = p.movement_command(p.MOVE, data, p.MASK_GRIPPER, p.STOP_AT_TARGET, 100)
        try:
            self.client.send_move(message, expected=3.0)
        except p.EdoError as exc:
            self.reason = str(exc)

    def alert(self, on: bool, message: str) -> None:
        """The e.DO has no alarm output: the alert is in the run's events only."""

    # -- robot.csv ---------------------------------------------------------------------
    def _row(self, now: float, q: FloatArray, sent: bool) -> None:
        feedback = self.client.feedback
        n = len(self.context.joint_names)
        measured = [math.radians(v) for v in feedback.positions[:n]] or [math.nan] * n
        age = now - feedback.received_at if feedback.count else math.nan
        values = [f"{v:.6f}" for v in (*q.tolist(), *measured)]
        self.rows.append(
            f"{now - self.started_at:.4f},{int(sent)},{age:.4f}," + ",".join(values) + "\n"
        )

    def _write_rows(self) -> None:
        run_dir = self.context.run_dir
        if run_dir is None or not run_dir.exists():
            return
        from paci_cli.io import atomic_write_text

        n = len(self.context.joint_names)
        header = ["wall_time", "sent", "feedback_age"]
        header += [f"cmd_q{i + 1}" for i in range(n)] + [f"meas_q{i + 1}" for i in range(n)]
        atomic_write_text(run_dir / "robot.csv", ",".join(header) + "\n" + "".join(self.rows))
