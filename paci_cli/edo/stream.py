"""``paci send-edo``'s streaming loop: a checked list of steps to acknowledged e.DO commands.

The plan's timing is carried per stretch of blended moves (a motion, or a run's stretch between
two stops): its override is the one at which the robot covers it in its planned time, scaled
by ``speed`` [%] of the plan's timing (:func:`stretch_override`), so a segment planned at half
speed runs at half speed. Deadlines follow each move's expected time at its override.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from paci_cli.edo import protocol as p
from paci_cli.edo.client import EdoClient, EdoOptions
from paci_cli.edo.heartbeat import Heartbeat
from paci_cli.edo.init import initialise
from paci_cli.edo.steps import Step
from paci_cli.edo.transport import DryRunTransport, Recorder, RoslibpyTransport, Transport

ACCELERATION_TIME = 0.5
"""Time the e.DO takes to reach full speed ($MTR_ACC_TIME) [s]; added to expected times."""


@dataclass(frozen=True)
class SendOptions:
    """How ``paci send-edo`` talks to the robot.

    Attributes:
        host: the robot's address (ignored with ``dry_run``).
        port: its rosbridge port.
        speed: the plan's timing in percent (100: as planned; 30: 30 % of its speed).
        record: where to write every frame sent and received (JSON lines).
        dry_run: connect to nothing (a scripted robot that answers at once).
        heartbeat: arm the robot's watchdog while streaming.
        client: timeouts and the window of moves in flight.
    """

    host: str | None = None
    port: int = 9090
    speed: int = 100
    record: Path | None = None
    dry_run: bool = False
    heartbeat: bool = False
    client: EdoOptions = field(default_factory=EdoOptions)

    def __post_init__(self) -> None:
        if not 1 <= self.speed <= 100:
            raise p.EdoError(f"--speed {self.speed}: the override is a percentage, 1..100")
        if not self.dry_run and not self.host:
            raise p.EdoError("give --host (or --dry-run)")


def stretch_override(
    deltas_deg: Sequence[Sequence[float]], planned: float, limits_deg: Sequence[float], speed: int
) -> int:
    """The override [%] at which the e.DO covers a stretch of blended moves in its planned time.

    The robot's motion at override o (a fraction) is a trapezoid along the moves in the norm
    max_j |Δq_j| / v_j: speed o, acceleration o² / t_a (full speed in t_a =
    :data:`ACCELERATION_TIME` at 100 %), so a stretch of norm length L takes (L + t_a) / o,
    or 2 √(L t_a) / o when it never reaches full speed.

    Args:
        deltas_deg: each move's joint displacement [deg].
        planned: the stretch's planned duration [s].
        limits_deg: joint speed limits [deg/s].
        speed: the plan's timing [%].
    """
    length = sum(
        max((abs(d) / v for d, v in zip(delta, limits_deg, strict=False)), default=0.0)
        for delta in deltas_deg
    )
    if planned <= 0 or length <= 0:
        return speed
    t_a = ACCELERATION_TIME
    k = length + t_a if length >= t_a else 2.0 * math.sqrt(length * t_a)
    wanted = planned * 100.0 / speed
    return min(100, max(1, math.ceil(100.0 * k / wanted - 1e-9)))


def expected_time(delta_deg: Sequence[float], limits_deg: Sequence[float], override: int) -> float:
    """A generous time for one move at ``override`` [%]: its cruise plus a full acceleration [s]."""
    full = max((abs(d) / v for d, v in zip(delta_deg, limits_deg, strict=False)), default=0.0)
    return (full + ACCELERATION_TIME) * 100.0 / override


def plan_overrides(steps: list[Step], limits_deg: Sequence[float], speed: int) -> list[int]:
    """Per step, the override of its stretch (moves up to one that stops at its target)."""
    out = [speed] * len(steps)
    previous: list[float] | None = None
    group: list[int] = []
    deltas: list[list[float]] = []
    for k, step in enumerate(steps):
        if step.kind != "move":
            continue
        target = list(step.joints_deg)
        deltas.append([b - a for a, b in zip(previous or target, target, strict=True)])
        previous = target
        group.append(k)
        if not step.fly:
            planned = sum(steps[i].duration for i in group)
            override = stretch_override(deltas, planned, limits_deg, speed)
            for i in group:
                out[i] = override
            group, deltas = [], []
    for i in group:
        out[i] = speed
    return out


def _transport(options: SendOptions, recorder: Recorder, fresh: bool) -> Transport:
    if options.dry_run:
        return DryRunTransport(recorder, p.INIT if fresh else p.CALIBRATED)
    return RoslibpyTransport(options.host or "", options.port, recorder)


def run_init(
    options: SendOptions,
    before_calibrating: Callable[[str], None] | None = None,
    on_step: Callable[[str], None] | None = None,
) -> list[str]:
    """Connect and bring the robot to CALIBRATED (:func:`paci_cli.edo.init.initialise`).

    A dry run plays a freshly powered robot and records the frames of the whole sequence.
    """
    recorder = Recorder(options.record)
    client = EdoClient(_transport(options, recorder, fresh=True), options.client)
    try:
        client.connect()
        return initialise(client, before_calibrating, on_step)
    finally:
        client.close()
        recorder.save()


def stream(
    steps: list[Step],
    velocity_limits: Sequence[float],
    options: SendOptions,
    confirm: Callable[[str], None] | None = None,
    on_step: Callable[[int, int, Step], None] | None = None,
    timeline: list[tuple[str, float]] | None = None,
    sleep: Callable[[float], None] = time.sleep,
    gripper_speed: float = 0.04,
) -> int:
    """Send checked ``steps``; return how many were sent and completed.

    Args:
        steps: from :mod:`paci_cli.edo.steps` (already checked against the limits).
        velocity_limits: joint speed limits [rad/s] (the plan's).
        options: connection and speed.
        confirm: called at each wait with its message; returns when the operator confirmed.
        on_step: called after each step with (done, total, step).
        timeline: receives the (ack/publish, time) events of the stream (benchmarks).
        sleep: how a dwell waits [s] (a dry run does not).
        gripper_speed: the fingers' speed at 100 % [m/s] (the plan's), for deadlines.

    Raises:
        EdoError: the stream was refused or failed (a cancel was sent).
    """
    recorder = Recorder(options.record, skip=(p.T_JOINTS,))
    transport = _transport(options, recorder, fresh=False)
    client = EdoClient(transport, options.client)
    limits = [math.degrees(v) for v in velocity_limits]
    wait = sleep if not options.dry_run else (lambda _s: None)
    ask = confirm or (lambda _m: None)
    sent = 0
    previous: list[float] | None = None
    overrides = plan_overrides(steps, limits, options.speed)
    try:
        client.connect((p.T_STATE, p.T_ACK, p.T_JOINTS))
        client.require_ready()
        previous = _approach(client, steps, limits, options)
        beat = Heartbeat(transport) if options.heartbeat and not options.dry_run else None
        if beat is not None:
            beat.__enter__()
        try:
            for index, step in enumerate(steps):
                if step.kind == "move":
                    target = list(step.joints_deg)
                    delta = [b - a for a, b in zip(previous or target, target, strict=True)]
                    ovr = overrides[index]
                    expected = expected_time(delta, limits, ovr)
                    delay = p.FLY if step.fly else p.STOP_AT_TARGET
                    client.move(
                        p.movement_command(p.MOVE, target, p.MASK_ARM, delay, ovr), expected
                    )
                    previous = target
                elif step.kind == "gripper":
                    client.finish()
                    width = step.width_mm or 0.0
                    data = [0.0] * 6 + [width]
                    # from the measured width, or across the whole stroke when unknown
                    here = client.feedback.positions
                    travel = abs(width - here[6]) if len(here) > 6 else 80.0
                    full = max(step.duration, travel / (gripper_speed * 1000.0))
                    expected = (full + ACCELERATION_TIME) * 100.0 / options.speed
                    message = p.movement_command(p.MOVE, data, p.MASK_GRIPPER, 0, options.speed)
                    client.move(message, expected)
                    client.finish()
                elif step.kind == "wait":
                    client.finish()
                    ask(step.message)
                else:
                    client.finish()
                    wait(step.duration)
                sent += 1
                if on_step is not None:
                    on_step(index + 1, len(steps), step)
            client.finish()
        finally:
            if beat is not None:
                beat.__exit__(None, None, None)
    except BaseException:
        client.cancel()
        raise
    finally:
        client.close()
        recorder.save()
        if timeline is not None:
            timeline.extend(client.timeline)
    return sent


def _approach(
    client: EdoClient, steps: list[Step], limits: list[float], options: SendOptions
) -> list[float] | None:
    """Move to the stream's first target when the robot stands elsewhere; return where it is.

    The robot's joints come from ``/usb_jnt_state`` (a dry run has none: it is taken to be
    at the start).
    """
    first = next((s for s in steps if s.kind == "move"), None)
    if first is None or options.dry_run:
        return None
    try:
        client.wait_for(lambda: client.feedback.count > 0, options.client.state_timeout, "")
    except p.EdoError:
        return None  # no joint feedback: the first move's deadline covers the distance
    here = list(client.feedback.positions[:6])
    target = list(first.joints_deg)
    delta = [b - a for a, b in zip(here, target, strict=True)]
    if max(abs(d) for d in delta) <= 0.5:
        return here
    message = p.movement_command(p.MOVE, target, p.MASK_ARM, p.STOP_AT_TARGET, options.speed)
    client.move(message, expected_time(delta, limits, options.speed))
    client.finish()
    return target


def frames(path: Path) -> list[dict[str, Any]]:
    """Read a record written by ``--record`` (JSON lines)."""
    import json

    return [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines() if line]
