"""Synthetic human traces (``paci trace``): the operator's body and a forearm that obstructs.

The torso stands still across the table. The forearm rests near the operator and, when asked
to, reaches across the robot's nominal path in one segment (at a fraction of that segment's
path, perpendicular to the tool's motion), stays, and withdraws. ``confirm`` events follow
every wait. Times follow the plan's nominal timeline (waits last ``confirm_after``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from paci_cli.errors import Diagnostic, UserError
from paci_cli.kin.robot import FloatArray, RobotModel
from paci_cli.plan.model import Plan

Row = tuple[float, str, tuple[float, ...], float, str]


@dataclass(frozen=True)
class Obstruction:
    """The forearm across segment ``segment``'s path.

    Attributes:
        segment: id of the obstructed segment.
        at: where along its path (fraction of its duration, 0..1).
        start: when the forearm arrives, after the segment's nominal start [s] (may be < 0).
        duration: how long it stays [s].
        approach: time to reach in and to withdraw [s].
    """

    segment: str
    at: float = 0.5
    start: float = 0.5
    duration: float = 3.0
    approach: float = 0.5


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
    n = int(np.ceil(end * rate)) + 1
    for k in range(n):
        t = k / rate
        rows.append(
            (t, "torso", (*operator.torso_bottom, *operator.torso_top), operator.torso_radius, "")
        )
        weight = 0.0
        if block is not None and obstruction is not None:
            arrive, _, _ = block
            a = obstruction.approach
            if arrive - a <= t < arrive:
                weight = (t - (arrive - a)) / a
            elif arrive <= t <= arrive + obstruction.duration:
                weight = 1.0
            elif arrive + obstruction.duration < t <= arrive + obstruction.duration + a:
                weight = 1.0 - (t - arrive - obstruction.duration) / a
        hand = rest_hand.copy()
        elbow = rest_elbow.copy()
        if block is not None and weight > 0:
            hand = (1 - weight) * rest_hand + weight * block[1]
            elbow = (1 - weight) * rest_elbow + weight * block[2]
        if jitter > 0:
            hand = hand + rng.uniform(-jitter, jitter, 3)
            elbow = elbow + rng.uniform(-jitter, jitter, 3)
        rows.append((t, "forearm", (*hand, *elbow), operator.forearm_radius, ""))
    for (_, end_), segment in zip(timeline, plan.segments, strict=True):
        if segment.tool is not None and segment.tool.action == "wait":
            rows.append((end_, "", (), 0.0, "confirm"))
    rows.sort(key=lambda r: (r[0], r[4] != ""))
    return rows
