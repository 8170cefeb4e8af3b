"""The online loop (DESIGN §6): fixed control step, sensor, distance, costs, switching, command.

Each cycle: read the latest sensor sample; compute the minimum robot-human distance (coal);
check the emergencies (e-stop, separation below the emergency distance, sensor fault), which
hand control to the fail-safe; let the segment's behaviour pick the cheapest controller; let
that controller set the path rate (or a new path); command the backend; record. A segment
starts only when the previous one has reported completion (paper §4).
"""

from __future__ import annotations

import hashlib
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from paci_cli.backends.base import RobotBackend
from paci_cli.behaviors import BEHAVIORS
from paci_cli.errors import Diagnostic, UserError
from paci_cli.human.sensor import Sensor, SensorOptions, SensorReading
from paci_cli.human.trace import HumanTrace
from paci_cli.kin.collision import CollisionWorld, DistanceQuery, ObstacleShape
from paci_cli.kin.robot import FloatArray, RobotModel
from paci_cli.plan.model import BehaviorRef, CostRef, Plan
from paci_cli.run.follower import Command
from paci_cli.run.latency import LatencyModel
from paci_cli.run.recorder import RunRecorder
from paci_cli.run.replanning import OnlinePlanning, Work, warm_up
from paci_cli.run.segment import SegmentRun

PAYLOAD_RADIUS = 0.026
"""Radius of the sphere that stands for a carried block [m] (a 30 mm cube's half-diagonal)."""

EXIT_CODES = {"completed": 0, "failsafe": 4, "interrupted": 130, "stalled": 1, "timeout": 1}


@dataclass(frozen=True)
class RunOptions:
    """Tunables of :func:`run_plan`.

    Attributes:
        rate: control rate [Hz].
        seed: seed of the online planners.
        max_time: the run ends (``timeout``) after this much simulated time [s]; ``None``:
            ten times the plan's nominal duration plus 60 s.
        behaviors: per segment id, a behaviour kind that replaces the plan's (with its default
            cost table and the plan's distances), e.g. to compare with ``unlimited_time_stop``.
        online_planning: the replan/reconnect planner settings.
        wait_for_enter: called at a wait without a confirm left in the trace; returns when
            the operator pressed ENTER (``--interactive``); ``None``: the run ends ``stalled``.
        confirm_after: an emulated operator who confirms every wait this long after it
            starts [s] (the trace's confirm events are then not used); ``None``: the k-th
            confirm of the trace ends the k-th wait (at once if it came before the wait).
    """

    rate: float = 100.0
    seed: int = 0
    max_time: float | None = None
    behaviors: dict[str, str] = field(default_factory=dict)
    online_planning: OnlinePlanning = field(default_factory=OnlinePlanning)
    wait_for_enter: Callable[[str], None] | None = None
    confirm_after: float | None = None

    def __post_init__(self) -> None:
        if not 1.0 <= self.rate <= 10_000.0:
            raise ValueError("rate must be within 1..10000 Hz")


@dataclass
class RunDiagnostics:
    """Wall-clock measurements of a run (benchmarks, ``--verbose``): never in its results.

    Attributes:
        planning: (kind, succeeded, wall time [s]) of every online planning attempt.
    """

    planning: list[tuple[str, bool, float]] = field(default_factory=list)


@dataclass
class RunContext:
    """What the segments and controllers share during a run."""

    robot: RobotModel
    static: list[ObstacleShape]
    backend: RobotBackend
    velocity_limits: FloatArray
    acceleration_limits: FloatArray
    step: float
    seed: int
    online_planning: OnlinePlanning
    recorder: RunRecorder | None
    reading: SensorReading
    latency_model: LatencyModel = field(default_factory=LatencyModel)
    noise_allowance: float = 0.005
    """How much closer than a detour's inflation the sensed human may seem before it counts as
    a virtual collision [m]: the sensor noise moves the capsules' ends."""
    diagnostics: RunDiagnostics = field(default_factory=lambda: RunDiagnostics())
    """Wall-clock measurements of this run: never part of its results."""
    detours: list[tuple[str, Any, float, FloatArray]] = field(default_factory=list)
    """(segment id, capsules sensed at planning, inflation kept [m], new path q) per detour."""
    cycle_times: list[float] = field(default_factory=list)
    """Wall time of every control cycle [s]."""
    planned_cycles: list[int] = field(default_factory=list)
    """Indices of the cycles in which an online plan was computed."""
    cycle: int = 0
    events: list[dict[str, Any]] = field(default_factory=list)

    def emit(self, kind: str, t: float, segment: str, **fields: Any) -> None:
        """Record an event."""
        record = {"time": round(t, 4), "segment": segment, "type": kind, **fields}
        self.events.append(record)
        if self.recorder is not None:
            self.recorder.event(record)

    def planning_latency(self, work: Work) -> float:
        """Simulated duration of an online planning attempt that did ``work`` [s]."""
        fixed = self.online_planning.latency
        if fixed is not None:
            return fixed
        return self.latency_model.latency(work.checks, work.gridpoints)

    def plan_seed(self, segment: int, attempt: int) -> int:
        """A distinct positive OMPL seed per online planning attempt."""
        digest = hashlib.sha256(f"run:{self.seed}:{segment}:{attempt}".encode()).digest()
        return int.from_bytes(digest[:4], "little") % 2_147_483_646 + 1


@dataclass
class RunResult:
    """The outcome: status, summary (as written to summary.json), events, and the context."""

    status: str
    summary: dict[str, Any]
    events: list[dict[str, Any]]
    context: RunContext

    @property
    def exit_code(self) -> int:
        """DESIGN §1: 0 completed, 4 fail-safe, 130 interrupted, 1 stalled or timed out."""
        return EXIT_CODES[self.status]


def _override(plan_behavior: BehaviorRef, kind: str) -> BehaviorRef:
    spec = BEHAVIORS.get(kind)
    return BehaviorRef(
        kind=kind,
        controllers=list(spec.controllers),
        costs={
            k: CostRef(base=c.base, dist=c.dist, delay=c.delay)
            for k, c in spec.default_costs.items()
        },
        reaction_distance=plan_behavior.reaction_distance,
        inflation_radius=plan_behavior.inflation_radius,
        emergency_distance=plan_behavior.emergency_distance,
        alert_distance=plan_behavior.alert_distance,
    )


def check_overrides(plan: Plan, behaviors: dict[str, str]) -> None:
    """Refuse overrides naming unknown segments or behaviours, or unsafe combinations."""
    ids = {s.id: s for s in plan.segments}
    problems = []
    for segment, kind in behaviors.items():
        if segment not in ids:
            problems.append(f"--behavior {segment}={kind}: the plan has no segment '{segment}'")
        elif kind not in BEHAVIORS:
            problems.append(f"--behavior {segment}={kind}: no behaviour '{kind}'")
        else:
            tool = ids[segment].tool
            wait = tool is not None and tool.action == "wait"
            if wait != (kind == "human_contact"):
                problems.append(
                    f"--behavior {segment}={kind}: waits take human_contact, and only waits do"
                )
    if problems:
        raise UserError(
            problems[0], [Diagnostic("--behavior", 0, 0, "run-option", p) for p in problems]
        )


def _segment_summary(run: SegmentRun, start: float, end: float) -> dict[str, Any]:
    s = run.stats
    return {
        "id": run.segment.id,
        "index": run.segment.index,
        "kind": run.segment.kind,
        "behavior": run.behavior.kind,
        "reaction_distance": run.distances.reaction,
        "inflation_radius": run.distances.inflation,
        "start": round(start, 4),
        "end": round(end, 4),
        "duration": round(end - start, 4),
        "nominal_duration": run.segment.nominal_duration,
        "stops": s.stops,
        "stopped_time": round(s.stopped_time, 4),
        "delay": round(s.delay, 4),
        "switches": s.switches,
        "controllers_used": s.used,
        "min_separation": None if math.isinf(s.min_separation) else round(s.min_separation, 4),
        "alerts": s.alerts,
        "replans": s.replans,
        "reconnects": s.reconnects,
        "failed_plans": s.failed_plans,
        "planning_time": round(s.planning_time, 4),
    }


def run_plan(
    plan: Plan,
    robot: RobotModel,
    sensor: Sensor,
    estops: list[float],
    confirms: list[float],
    backend: RobotBackend,
    options: RunOptions | None = None,
    recorder: RunRecorder | None = None,
    on_cycle: Callable[[float, SegmentRun, float], None] | None = None,
) -> RunResult:
    """Execute a plan against a sensed human on a backend.

    Args:
        plan: the compiled plan (already checked against ``robot``).
        robot: the robot model the plan was compiled for.
        sensor: gives the latest reading at a time.
        estops: times of emergency stops [s].
        confirms: times of the operator's confirmations [s], one per wait, in order.
        backend: where the commands go.
        options: tunables.
        recorder: writes the run directory, or ``None``.
        on_cycle: called after every cycle with (time, segment, distance), for live views.
    """
    options = options or RunOptions()
    check_overrides(plan, options.behaviors)
    if any(k in ("replan", "reconnect") for s in plan.segments for k in s.behavior.controllers):
        warm_up()
    step = 1.0 / options.rate
    static = [
        ObstacleShape(o.name, o.kind, tuple(o.dims), tuple(o.translation), tuple(o.quaternion))  # type: ignore[arg-type]
        for o in plan.scene
    ]
    context = RunContext(
        robot=robot,
        static=static,
        backend=backend,
        velocity_limits=np.array(plan.robot.limits.velocity),
        acceleration_limits=np.array(plan.robot.limits.acceleration),
        step=step,
        seed=options.seed,
        online_planning=options.online_planning,
        recorder=recorder,
        reading=sensor.read(0.0),
        latency_model=LatencyModel.for_robot(
            robot.name, len(CollisionWorld(robot, static).geometry.collisionPairs)
        ),
        noise_allowance=0.005 + 2.0 * getattr(getattr(sensor, "options", None), "noise", 0.0),
    )
    nominal = sum(s.nominal_duration for s in plan.segments)
    max_time = options.max_time if options.max_time is not None else 10 * nominal + 60.0
    query = DistanceQuery(robot, PAYLOAD_RADIUS)
    q = np.array(plan.robot.home)
    backend.start(q)
    pending_confirms = sorted(confirms)
    first_estop = min(estops) if estops else math.inf
    summaries: list[dict[str, Any]] = []
    status = "completed"
    reason = ""
    t = 0.0
    k = 0
    index = 0
    failsafe_reason: str | None = None
    last_sample = -2

    def start_segment(i: int, now: float, previous: Command | None) -> SegmentRun:
        ref = plan.segments[i]
        behavior = ref.behavior
        if ref.id in options.behaviors:
            behavior = _override(behavior, options.behaviors[ref.id])
        run = SegmentRun(context, ref, behavior, now, previous)
        if failsafe_reason is not None:
            run.enter_failsafe(now)
        context.emit(
            "segment_start", now, ref.id, behavior=behavior.kind, controller=run.active_name
        )
        if (
            ref.tool is not None
            and ref.tool.action in ("open", "close")
            and ref.tool.width_after is not None
        ):
            backend.gripper(ref.tool.width_after)
            query.set_carrying(ref.tool.action == "close")
        return run

    current = start_segment(0, 0.0, None)
    segment_start = 0.0
    try:
        while True:
            began = time.perf_counter()
            t = k * step
            reading = sensor.read(t)
            context.reading = reading
            if reading.sample != last_sample:
                query.set_capsules(reading.capsules)
                last_sample = reading.sample
                if recorder is not None:
                    recorder.sample(t, reading.names, reading.capsules)
            q = backend.read_state()
            distance = query.distance(q)
            if failsafe_reason is None:
                cause = None
                if t >= first_estop:
                    cause = "emergency stop (estop event)"
                elif reading.fault is not None:
                    cause = f"sensor fault: {reading.fault}"
                    context.emit("sensor_fault", t, current.segment.id, detail=reading.fault)
                elif not math.isfinite(distance) and len(reading.names) > 0:
                    cause = "sensor fault: invalid separation"
                elif (
                    distance < current.distances.emergency
                    and current.active_name != "allowed_contact"
                ):
                    cause = (
                        f"separation {distance:.3f} m below the emergency distance "
                        f"{current.distances.emergency:g} m"
                    )
                if cause is not None:
                    failsafe_reason = cause
                    context.emit("failsafe", t, current.segment.id, reason=cause)
                    current.enter_failsafe(t)
            if current.is_wait and not current.confirmed and failsafe_reason is None:
                if options.confirm_after is not None:
                    if t >= segment_start + options.confirm_after - 1e-9:
                        current.confirm(t)
                elif pending_confirms and pending_confirms[0] <= t:
                    pending_confirms.pop(0)
                    current.confirm(t)
                elif not pending_confirms:
                    if options.wait_for_enter is None:
                        status, reason = (
                            "stalled",
                            f"no confirmation left for wait '{current.segment.id}'",
                        )
                        break
                    options.wait_for_enter(current.segment.tool.message or current.segment.id)  # type: ignore[union-attr]
                    current.confirm(t)
            command = current.step(t, step, distance)
            backend.write_command(command.q, command.qd)
            if recorder is not None:
                recorder.cycle(
                    t,
                    current.segment.id,
                    current.active_name,
                    current.costs,
                    distance,
                    current.follower.progress(),
                    current.follower.sigma,
                    command.q,
                )
            context.cycle_times.append(time.perf_counter() - began)
            if on_cycle is not None:
                on_cycle(t, current, distance)
            k += 1
            context.cycle = k
            if failsafe_reason is not None and current.follower.stopped:
                backend.stop()
                status, reason = "failsafe", failsafe_reason
                summaries.append(_segment_summary(current, segment_start, t + step))
                break
            if current.done:
                end = t + step
                current.finish(end)
                context.emit(
                    "segment_end", end, current.segment.id, duration=round(end - segment_start, 4)
                )
                summaries.append(_segment_summary(current, segment_start, end))
                index += 1
                if index >= len(plan.segments):
                    break
                current = start_segment(index, end, current.follower.last)
                segment_start = end
            if t >= max_time:
                status, reason = "timeout", f"the run exceeded {max_time:g} s of simulated time"
                break
            if backend.realtime:
                time.sleep(max(0.0, step - (time.perf_counter() - began)))
    except KeyboardInterrupt:
        status, reason = "interrupted", "interrupted by the user (Ctrl-C)"
        backend.stop()
    except Exception as exc:  # an internal error: the fail-safe ends the run
        import traceback

        status = "failsafe"
        reason = f"internal error: {type(exc).__name__}: {exc}"
        context.emit(
            "failsafe",
            k * step,
            current.segment.id,
            reason=reason,
            traceback=traceback.format_exc(),
        )
        backend.stop()
    end_time = k * step
    if status != "completed" and (not summaries or summaries[-1]["id"] != current.segment.id):
        summaries.append(_segment_summary(current, segment_start, end_time))
    attempts = [e for e in context.events if e["type"] in ("replan", "reconnect")]
    summary = {
        "status": status,
        "reason": reason,
        "total_time": round(end_time, 4),
        "nominal_time": round(nominal, 4),
        "cycles": k,
        "rate": options.rate,
        "seed": options.seed,
        "plan": {"task": plan.task.name, "sha256": plan.content_sha256, "seed": plan.seed},
        "behavior_overrides": options.behaviors,
        "confirm_after": options.confirm_after,
        "segments": summaries,
        "planning": {
            "attempts": len(attempts),
            "failed": sum(1 for e in attempts if not e["ok"]),
            "validity_checks": sum(e["validity_checks"] for e in attempts),
            "simulated_time": round(sum(e["latency"] for e in attempts), 4),
            "budget": options.online_planning.budget,
            "latency": "model"
            if options.online_planning.latency is None
            else options.online_planning.latency,
        },
    }
    context.emit("run_end", end_time, current.segment.id, status=status, reason=reason)
    if recorder is not None:
        recorder.finish(summary)
    backend.close()
    return RunResult(status, summary, context.events, context)


def simulate(
    plan: Plan,
    robot: RobotModel,
    trace: HumanTrace,
    sensor_options: SensorOptions,
    options: RunOptions | None = None,
    recorder: RunRecorder | None = None,
    on_cycle: Callable[[float, SegmentRun, float], None] | None = None,
) -> RunResult:
    """Run a plan on the simulated robot against a trace seen through the emulated sensor."""
    from paci_cli.backends.sim import SimBackend
    from paci_cli.human.sensor import EmulatedSensor

    return run_plan(
        plan,
        robot,
        EmulatedSensor(trace, sensor_options),
        trace.estops(),
        trace.confirms(),
        SimBackend(),
        options,
        recorder,
        on_cycle,
    )
