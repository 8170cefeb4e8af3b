"""Synthetic human traces (``paci trace``): the operator's body and a forearm that obstructs.

The torso stands still across the table. The forearm rests near the operator and, when asked
to, reaches across the robot's nominal path in one segment (at a fraction of that segment's
path, perpendicular to the tool's motion), stays, and withdraws. ``confirm`` events follow
every wait. Times follow the plan's nominal timeline (waits last ``confirm_after``).

Two ways to reach in: by default the forearm blends from its rest pose to the blocking pose
in ``approach`` seconds. With a ``speed`` it *approaches*: it first moves (in ``approach``
seconds) to the start of a straight line along its own axis, hand first, whose hand end is
``distance`` from the path point, then slides along that line onto the path at ``speed``
(e.g. the ISO/TS 15066 hand speed, 1.6 m/s), arriving at ``start``; it withdraws the same way.
During the straight approach and withdrawal the trace has a row every centimetre of travel,
so a sensor of any rate sees the arm where it is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from paci_cli.errors import Diagnostic, UserError
from paci_cli.kin.robot import FloatArray, RobotModel
from paci_cli.plan.model import Plan

Row = tuple[float, str, tuple[float, ...], float, str]

MAX_APPROACH = 2.0
"""Farthest start of a straight approach from the path [m]."""

ROW_SPACING = 0.01
"""Travel between two forearm rows during a straight approach [m]."""


@dataclass(frozen=True)
class Obstruction:
    """The forearm across segment ``segment``'s path.

    Attributes:
        segment: id of the obstructed segment.
        at: where along its path (fraction of its duration, 0..1).
        start: when the forearm arrives, after the segment's nominal start [s] (may be < 0).
        duration: how long it stays [s].
        approach: time to reach in and to withdraw [s]; with ``speed``, the time to get to
            the start of the straight approach.
        speed: the speed of a straight approach onto the path [m/s], or ``None`` (blend from
            the rest pose in ``approach`` seconds).
        distance: where the straight approach starts: the gap between the hand end and the
            path point [m].
    """

    segment: str
    at: float = 0.5
    start: float = 0.5
    duration: float = 3.0
    approach: float = 0.5
    speed: float | None = None
    distance: float = 0.4

    def __post_init__(self) -> None:
        problems = []
        if not 0.0 <= self.at <= 1.0:
            problems.append(f"at={self.at:g} must be within 0..1")
        if not math.isfinite(self.start):
            problems.append("start must be a finite number of seconds")
        if not (math.isfinite(self.duration) and self.duration >= 0):
            problems.append(f"duration={self.duration:g} s must be >= 0")
        if not (math.isfinite(self.approach) and self.approach > 0):
            problems.append(f"approach={self.approach:g} s must be > 0")
        if self.speed is not None and not (math.isfinite(self.speed) and self.speed > 0):
            problems.append(f"speed={self.speed:g} m/s must be > 0")
        if not (math.isfinite(self.distance) and 0 <= self.distance <= MAX_APPROACH):
            problems.append(f"distance={self.distance:g} m must be within 0..{MAX_APPROACH:g}")
        if problems:
            raise ValueError("; ".join(problems))

    def approach_time(self, operator: Operator) -> float:
        """Duration of the straight approach at ``speed`` [s] (0 without a speed)."""
        if self.speed is None:
            return 0.0
        return self.travel(operator) / self.speed

    def travel(self, operator: Operator) -> float:
        """Length of the straight approach [m]: from ``distance`` off the path to across it."""
        return self.distance + operator.forearm_radius + operator.forearm_length / 2


@dataclass(frozen=True)
class Operator:
    """The operator's body: torso capsule, forearm rest pose and size [m]."""

    torso_bottom: tuple[float, float, float] = (1.0, 0.0, 0.20)
    torso_top: tuple[float, float, float] = (1.0, 0.0, 0.70)
    torso_radius: float = 0.18
    forearm_rest: tuple[float, float, float] = (0.85, 0.0, 0.15)
    forearm_length: float = 0.26
    forearm_radius: float = 0.045


def nominal_timeline(plan: Plan, confirm_after: float) -> list[tuple[float, float]]:
    """Nominal (start, end) of every plan segment [s], a wait lasting ``confirm_after``."""
    t = 0.0
    out = []
    for segment in plan.segments:
        wait = segment.tool is not None and segment.tool.action == "wait"
        duration = confirm_after if wait else segment.nominal_duration
        out.append((t, t + duration))
        t += duration
    return out


def _blocking_pose(
    robot: RobotModel, plan: Plan, segment: str, at: float, length: float
) -> tuple[FloatArray, FloatArray]:
    ref = next(s for s in plan.segments if s.id == segment)
    q = np.array(ref.trajectory.q)
    i = int(np.clip(round(at * (len(q) - 1)), 1, len(q) - 2)) if len(q) > 2 else 0
    here = robot.tool_pose(q[i]).translation
    ahead = robot.tool_pose(q[min(i + 1, len(q) - 1)]).translation
    before = robot.tool_pose(q[max(i - 1, 0)]).translation
    motion = ahead - before
    axis = np.cross(motion, [0.0, 0.0, 1.0])
    if np.linalg.norm(axis) < 1e-9:
        axis = np.array([1.0, 0.0, 0.0])
    axis /= np.linalg.norm(axis)
    if axis[0] < 0:  # the elbow end towards the operator (+x)
        axis = -axis
    return here - axis * length / 2, here + axis * length / 2


def _forearm_pose(
    t: float,
    obstruction: Obstruction | None,
    block: tuple[float, FloatArray, FloatArray] | None,
    rest: tuple[FloatArray, FloatArray],
    operator: Operator,
) -> tuple[FloatArray, FloatArray]:
    """The forearm's (hand, elbow) at time ``t`` [m]."""
    if block is None or obstruction is None:
        return rest
    arrive, hand, elbow = block
    a = obstruction.approach
    leave = arrive + obstruction.duration
    if obstruction.speed is None:
        if arrive - a <= t < arrive:
            w = (t - (arrive - a)) / a
        elif arrive <= t <= leave:
            w = 1.0
        elif leave < t <= leave + a:
            w = 1.0 - (t - leave) / a
        else:
            return rest
        return (1 - w) * rest[0] + w * hand, (1 - w) * rest[1] + w * elbow
    axis = (elbow - hand) / np.linalg.norm(elbow - hand)
    shift = axis * obstruction.travel(operator)
    line = (hand + shift, elbow + shift)
    glide = obstruction.approach_time(operator)
    begin, end = arrive - glide, leave + glide
    if begin - a <= t < begin:
        w = (t - (begin - a)) / a
        return (1 - w) * rest[0] + w * line[0], (1 - w) * rest[1] + w * line[1]
    if begin <= t < arrive:
        w = (arrive - t) / glide  # 1 at the start of the line, 0 on the path
        return hand + w * shift, elbow + w * shift
    if arrive <= t <= leave:
        return hand, elbow
    if leave < t <= end:
        w = (t - leave) / glide
        return hand + w * shift, elbow + w * shift
    if end < t <= end + a:
        w = 1.0 - (t - end) / a
        return (1 - w) * rest[0] + w * line[0], (1 - w) * rest[1] + w * line[1]
    return rest


def _forearm_times(
    end: float,
    rate: float,
    obstruction: Obstruction | None,
    arrive: float | None,
    operator: Operator,
) -> list[float]:
    """Row times of the forearm: every 1 / ``rate``, and every centimetre of an approach."""
    n = int(np.ceil(end * rate)) + 1
    times = [k / rate for k in range(n)]
    if obstruction is None or obstruction.speed is None or arrive is None:
        return times
    glide = obstruction.approach_time(operator)
    steps = max(1, int(np.ceil(obstruction.travel(operator) / ROW_SPACING)))
    leave = arrive + obstruction.duration
    extra = [arrive - glide + glide * j / steps for j in range(steps + 1)]
    extra += [leave + glide * j / steps for j in range(steps + 1)]
    return sorted({round(x, 9) for x in [*times, *(x for x in extra if 0 <= x <= end)]})


def synthesize(
    plan: Plan,
    robot: RobotModel,
    obstruction: Obstruction | None = None,
    operator: Operator | None = None,
    confirm_after: float = 2.0,
    rate: float = 10.0,
    jitter: float = 0.0,
    seed: int = 0,
    tail: float = 60.0,
) -> list[Row]:
    """Rows of a trace for ``plan`` (see the module doc); deterministic for a seed."""
    operator = operator or Operator()
    timeline = nominal_timeline(plan, confirm_after)
    ids = [s.id for s in plan.segments]
    rows: list[Row] = []
    rest_hand = np.array(operator.forearm_rest) - np.array([operator.forearm_length, 0, 0]) / 2
    rest_elbow = np.array(operator.forearm_rest) + np.array([operator.forearm_length, 0, 0]) / 2
    block = None
    if obstruction is not None:
        if obstruction.segment not in ids:
            raise UserError(
                f"no segment '{obstruction.segment}'",
                [
                    Diagnostic(
                        "--segment",
                        0,
                        0,
                        "run-option",
                        f"the plan has no segment '{obstruction.segment}'",
                    )
                ],
            )
        hand, elbow = _blocking_pose(
            robot, plan, obstruction.segment, obstruction.at, operator.forearm_length
        )
        arrive = timeline[ids.index(obstruction.segment)][0] + obstruction.start
        block = (arrive, hand, elbow)
    end = timeline[-1][1] + tail
    rng = np.random.default_rng(seed)
    torso = (*operator.torso_bottom, *operator.torso_top)
    for k in range(int(np.ceil(end * rate)) + 1):
        rows.append((k / rate, "torso", torso, operator.torso_radius, ""))
    times = _forearm_times(end, rate, obstruction, block[0] if block else None, operator)
    for t in times:
        hand, elbow = _forearm_pose(t, obstruction, block, (rest_hand, rest_elbow), operator)
        if jitter > 0:
            hand = hand + rng.uniform(-jitter, jitter, 3)
            elbow = elbow + rng.uniform(-jitter, jitter, 3)
        rows.append((t, "forearm", (*hand, *elbow), operator.forearm_radius, ""))
    for (_, end_), segment in zip(timeline, plan.segments, strict=True):
        if segment.tool is not None and segment.tool.action == "wait":
            rows.append((end_, "", (), 0.0, "confirm"))
    rows.sort(key=lambda r: (r[0], r[4] != "", r[1] != "torso"))
    return rows
