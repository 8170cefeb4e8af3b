"""The e.DO command stream of a plan (nominal) or of a run (what the controllers did).

A motion segment becomes joint waypoints blended with the fly delay, the last one stopping at
its target: at least ``resolution`` of them, at most ``max_gap`` apart in planned time, and
as many more as keep the straight joint-space chord between two waypoints within
``tolerance`` of the path's tool positions (a detour arrives where the controller chose).
A run's stops become a stop and a dwell where the robot stood; tool segments become gripper
moves (mm); waits wait for ENTER or for the run's recorded confirmation time. The stream
starts by commanding the gripper to the plan's starting width. Every target is checked
against the joint limits before anything is sent.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from paci_cli.edo.protocol import EdoError, degrees
from paci_cli.plan.model import Plan

if TYPE_CHECKING:
    from paci_cli.kin.robot import RobotModel

ToolPosition = Callable[[Sequence[float]], tuple[float, float, float]]
"""Tool position [m] in the base frame of a configuration [rad]."""


@dataclass(frozen=True)
class Sampling:
    """How a path becomes waypoints.

    Attributes:
        resolution: waypoints per motion at least.
        max_gap: planned time between two waypoints at most [s].
        tolerance: the chord between two waypoints stays this close to the path's tool
            positions [m] (checked when ``tool`` is given).
        tool: forward kinematics of the tool, or ``None`` to skip the chord check.
    """

    resolution: int = 5
    max_gap: float = 0.25
    tolerance: float = 0.005
    tool: ToolPosition | None = None

    def __post_init__(self) -> None:
        if self.resolution < 1:
            raise ValueError("resolution must be at least 1")
        if not self.max_gap > 0 or not self.tolerance > 0:
            raise ValueError("max_gap and tolerance must be positive")


class Step(NamedTuple):
    """One element of the stream.

    Attributes:
        kind: ``move``, ``gripper``, ``wait`` or ``dwell``.
        segment: the plan segment it belongs to.
        joints_deg: target [deg] for a move.
        duration: planned time to reach it, or the dwell/wait time [s].
        fly: blend into the next move.
        width_mm: gripper target [mm].
        message: shown at a wait.
    """

    kind: str
    segment: str
    joints_deg: tuple[float, ...] = ()
    duration: float = 0.0
    fly: bool = False
    width_mm: float | None = None
    message: str = ""


def select(plan: Plan, spec: str | None) -> list[str]:
    """Segment ids of ``A..B`` (inclusive, by id or 1-based index), or all."""
    ids = [s.id for s in plan.segments]
    if not spec:
        return ids
    first, _, last = spec.partition("..")

    def index(token: str) -> int:
        token = token.strip()
        if token.isdigit() and 1 <= int(token) <= len(ids):
            return int(token) - 1
        if token in ids:
            return ids.index(token)
        raise EdoError(
            f"--segments {spec!r}: no segment {token!r}", "give ids or 1-based indices, A..B"
        )

    a = index(first)
    b = index(last) if last else a
    if b < a:
        raise EdoError(f"--segments {spec!r}: the range runs backwards")
    return ids[a : b + 1]


def _deviation(q: list[list[float]], a: int, b: int, tool: ToolPosition) -> tuple[float, int]:
    """Largest distance [m] of the path's tool positions from the chord a→b, and where."""
    worst, where = 0.0, a
    qa, qb = q[a], q[b]
    for k in range(a + 1, b):
        s = (k - a) / (b - a)
        chord = tool([x + s * (y - x) for x, y in zip(qa, qb, strict=True)])
        here = tool(q[k])
        d = math.dist(chord, here)
        if d > worst:
            worst, where = d, k
    return worst, where


def _waypoints(
    q: list[list[float]], t: list[float], sampling: Sampling
) -> list[tuple[list[float], float]]:
    n = len(q)
    if n < 2:
        return []
    picks = {round(k * (n - 1) / sampling.resolution) for k in range(1, sampling.resolution + 1)}
    previous = 0
    for k in sorted(picks):  # no two waypoints more than max_gap apart
        while t[k] - t[previous] > sampling.max_gap + 1e-9:
            nxt = previous + 1
            while nxt + 1 < k and t[nxt + 1] - t[previous] <= sampling.max_gap + 1e-9:
                nxt += 1
            picks.add(nxt)
            previous = nxt
        previous = k
    if sampling.tool is not None:  # split chords that leave the path until all are close
        ordered = sorted({0, *picks})
        stack = list(itertools.pairwise(ordered))
        while stack:
            a, b = stack.pop()
            if b - a < 2:
                continue
            worst, where = _deviation(q, a, b, sampling.tool)
            if worst > sampling.tolerance:
                picks.add(where)
                stack += [(a, where), (where, b)]
    out, previous = [], 0
    for k in sorted(picks):
        out.append((q[k], t[k] - t[previous]))
        previous = k
    return out


def _start_width(plan: Plan, first_segment: str) -> list[Step]:
    """The gripper commanded to the width the plan assumes at the first chosen segment."""
    gripper = plan.robot.gripper
    if gripper is None:
        return []
    width = gripper.initial_width
    for segment in plan.segments:
        if segment.id == first_segment:
            break
        if segment.tool is not None and segment.tool.width_after is not None:
            width = segment.tool.width_after
    return [Step("gripper", first_segment, duration=0.0, width_mm=round(width * 1000, 3))]


def from_plan(plan: Plan, segments: list[str], sampling: Sampling) -> list[Step]:
    """The nominal stream of the chosen segments."""
    steps: list[Step] = _start_width(plan, segments[0]) if segments else []
    for segment in plan.segments:
        if segment.id not in segments:
            continue
        tool = segment.tool
        if tool is not None and tool.action == "wait":
            steps.append(Step("wait", segment.id, message=tool.message or segment.id))
        elif tool is not None and tool.width_after is not None:
            duration = segment.nominal_duration
            steps.append(
                Step(
                    "gripper",
                    segment.id,
                    duration=duration,
                    width_mm=round(tool.width_after * 1000, 3),
                )
            )
        else:
            tr = segment.trajectory
            points = _waypoints(tr.q, tr.t, sampling)
            for k, (q, dt) in enumerate(points):
                steps.append(
                    Step("move", segment.id, tuple(degrees(q)), dt, fly=k < len(points) - 1)
                )
    return steps


def from_run(run_dir: Path, plan: Plan, segments: list[str], sampling: Sampling) -> list[Step]:
    """What the run did: its commanded path, stopping and dwelling where it stopped.

    The run directory is read and checked against the plan first
    (:func:`paci_cli.results.directory.check_against_plan`): its plan, segments, joint limits and
    continuity, so an edited telemetry.csv is refused, never streamed.
    """
    from paci_cli.results.directory import check_against_plan, read_run_directory

    run = read_run_directory(run_dir)
    check_against_plan(run, plan)
    columns = run.telemetry
    rows = [
        dict(zip(columns, values, strict=True)) for values in zip(*columns.values(), strict=True)
    ]
    joints = run.joints
    by_id = {s.id: s for s in plan.segments}
    steps: list[Step] = _start_width(plan, segments[0]) if segments else []
    for seg in run.summary.segments:
        if seg.id not in segments:
            continue
        ref = by_id[seg.id]
        tool = ref.tool
        if tool is not None and tool.action == "wait":
            steps.append(
                Step("dwell", seg.id, duration=seg.duration, message=tool.message or seg.id)
            )
            continue
        if tool is not None and tool.width_after is not None:
            steps.append(
                Step(
                    "gripper",
                    seg.id,
                    duration=seg.duration,
                    width_mm=round(tool.width_after * 1000, 3),
                )
            )
            continue
        mine = [r for r in rows if r["segment"] == seg.id]
        # split into moving stretches and stops (path rate 0 away from the ends)
        stretch: list[dict[str, str]] = []
        stopped_since: float | None = None
        for r in mine:
            moving = float(r["rate"]) > 0.0
            if moving:
                if stopped_since is not None:
                    pause = float(r["time"]) - stopped_since
                    if pause >= 1.0:
                        steps.append(Step("dwell", seg.id, duration=pause))
                    stopped_since = None
                stretch.append(r)
            else:
                if stretch:
                    steps += _stretch(stretch, joints, sampling, seg.id)
                    stretch = []
                if stopped_since is None:
                    stopped_since = float(r["time"])
        if stretch:
            steps += _stretch(stretch, joints, sampling, seg.id)
    return steps


def _stretch(
    rows: list[dict[str, str]], joints: list[str], sampling: Sampling, segment: str
) -> list[Step]:
    q = [[float(r[j]) for j in joints] for r in rows]
    t = [float(r["time"]) for r in rows]
    points = _waypoints(q, t, sampling)
    return [
        Step("move", segment, tuple(degrees(p)), dt, fly=k < len(points) - 1)
        for k, (p, dt) in enumerate(points)
    ]


def check(steps: list[Step], plan: Plan) -> None:
    """Refuse a stream with a joint target beyond the limits or a gripper width off 0-80 mm."""
    lower = [math.degrees(v) for v in plan.robot.limits.lower]
    upper = [math.degrees(v) for v in plan.robot.limits.upper]
    names = plan.robot.joint_names
    for k, step in enumerate(steps):
        for j, value in enumerate(step.joints_deg):
            if not (lower[j] - 1e-6 <= value <= upper[j] + 1e-6) or not math.isfinite(value):
                raise EdoError(
                    f"step {k} of segment '{step.segment}': {names[j]} = {value:.3f} deg is "
                    f"outside [{lower[j]:.1f}, {upper[j]:.1f}] deg; nothing was sent"
                )
        if step.width_mm is not None and not 0.0 <= step.width_mm <= 80.0:
            raise EdoError(
                f"step {k} of segment '{step.segment}': gripper width {step.width_mm} mm is "
                "outside 0-80 mm"
            )


def steps_to_send(
    source: Path, plan: Plan, robot: RobotModel, segments: str | None, resolution: int
) -> list[Step]:
    """The checked steps of a plan file or of a run directory of it (``segments``: ``A..B``).

    Raises:
        EdoError: a step beyond the robot's limits (nothing is sent).
        UserError: a run directory that is not the plan's, or was edited.
    """

    def tool(q: Any) -> tuple[float, float, float]:
        x, y, z = robot.tool_pose(np.asarray(q, dtype=float)).translation
        return (float(x), float(y), float(z))

    sampling = Sampling(resolution=resolution, tool=tool)
    chosen = select(plan, segments)
    if source.is_dir():
        steps = from_run(source, plan, chosen, sampling)
    else:
        steps = from_plan(plan, chosen, sampling)
    check(steps, plan)
    return steps
