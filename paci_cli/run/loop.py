"""The online loop (DESIGN §6): fixed control step, sensor, distance, costs, switching, command.

Each cycle (:meth:`OnlineRun.cycle`): sense — read the latest sensor sample and the robot's
joints, compute the minimum robot-human distance (coal); guard — the emergencies (e-stop,
separation below the emergency distance, sensor fault) hand control to the fail-safe; confirm
— a wait ends on the operator's confirmation; act — the segment's behaviour picks the cheapest
controller, which sets the path rate (or a new path), and the backend is commanded; the alarm
follows the separation; the observers (recorder, live view) are told. A segment starts only when
the previous one has reported completion (paper §4).
"""

from __future__ import annotations

import gc
import math
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from paci_cli.backends.base import RobotBackend
from paci_cli.human.prediction.separation import PredictedSeparation, PredictionSetting, resolve
from paci_cli.human.sensor import Sensor, SensorOptions, SensorReading
from paci_cli.human.trace import HumanTrace
from paci_cli.kin.collision import DistanceQuery, ObstacleShape
from paci_cli.kin.robot import RobotModel
from paci_cli.plan.model import Plan
from paci_cli.results.summary import (
    PlanningSummary,
    PlanRef,
    PredictionSummary,
    RunSummary,
    Status,
)
from paci_cli.run.alarm import Alarm
from paci_cli.run.context import RunContext, latency_model
from paci_cli.run.follower import Command, prepare
from paci_cli.run.hold import fast_forward
from paci_cli.run.observers import LiveView, RecorderObserver, RunObserver
from paci_cli.run.options import RunOptions
from paci_cli.run.overrides import check_overrides, override_behavior
from paci_cli.run.recorder import RunRecorder
from paci_cli.run.replanning import PlanningGuardExceeded, warm_up
from paci_cli.run.segment import SegmentRun, reference_of

PAYLOAD_RADIUS = 0.026
"""Radius of the sphere that stands for a carried block [m] (a 30 mm cube's half-diagonal)."""

GC_EVERY = 500
"""Cycles between the loop's collections of young garbage (the recorder's flush period)."""


def _generation(collection: int) -> int:
    """The generation the loop's ``collection``-th collection reaches [-].

    The collector is off inside the loop; every tenth collection also reaches the middle
    generation and every hundredth all of them, so a long (live) run reclaims its cyclic
    garbage too (at 100 Hz: every 50 s and every 8 min 20 s).
    """
    return 2 if collection % 100 == 99 else 1 if collection % 10 == 9 else 0


@dataclass
class RunResult:
    """The outcome: the summary (as written to summary.json), the events, and the context."""

    summary: RunSummary
    events: list[dict[str, Any]]
    context: RunContext

    @property
    def status(self) -> Status:
        """Completed / failsafe / interrupted / stalled / timeout."""
        return self.summary.status

    @property
    def exit_code(self) -> int:
        """DESIGN §1: 0 completed, 4 fail-safe, 130 interrupted, 1 stalled or timed out."""
        return self.summary.exit_code


class OnlineRun:
    """One execution of a plan: the tick loop and its named steps."""

    def __init__(
        self,
        plan: Plan,
        robot: RobotModel,
        sensor: Sensor,
        estops: list[float],
        confirms: list[float],
        backend: RobotBackend,
        options: RunOptions,
        observers: list[RunObserver],
    ) -> None:
        self.plan = plan
        self.sensor = sensor
        self.backend = backend
        self.options = options
        self.observers = observers
        self.step = 1.0 / options.rate
        static = [
            ObstacleShape(o.name, o.kind, tuple(o.dims), tuple(o.translation), tuple(o.quaternion))  # type: ignore[arg-type]
            for o in plan.scene
        ]
        self.context = RunContext(
            robot=robot,
            static=static,
            backend=backend,
            velocity_limits=np.array(plan.robot.limits.velocity),
            acceleration_limits=np.array(plan.robot.limits.acceleration),
            step=self.step,
            seed=options.seed,
            online_planning=options.online_planning,
            planning_budget=options.planning_budget,
            reading=sensor.read(0.0),
            latency_model=latency_model(robot, static),
            noise_allowance=0.005 + 2.0 * sensor.noise,
            listeners=list(observers),
            shortcut_rest=options.shortcut_rest,
        )
        self.nominal = sum(s.nominal_duration for s in plan.segments)
        self.max_time = (
            options.max_time if options.max_time is not None else 10 * self.nominal + 60.0
        )
        self.query = DistanceQuery(robot, PAYLOAD_RADIUS)
        # what a segment's start needs that does not depend on the run, made before the loop
        self.behaviors = [
            override_behavior(s.behavior, options.behaviors[s.id])
            if s.id in options.behaviors
            else s.behavior
            for s in plan.segments
        ]
        self.settings = [resolve(b, options.prediction) for b in self.behaviors]
        for ref, behavior in zip(plan.segments, self.behaviors, strict=True):
            prepare(reference_of(ref), self.step)
            self.context.online_with(options.planning_budget or behavior.replan_budget)
        # prediction (docs/prediction.md): the segments decide on the separation predicted
        settings = [resolve(s.behavior, options.prediction) for s in plan.segments]
        self.prediction = PredictedSeparation(self.query, sensor.noise, settings)
        self.setting = PredictionSetting()
        self.predicted: float | None = None
        self.alarm = Alarm(backend)
        self.pending_confirms = sorted(confirms)
        self.first_estop = min(estops) if estops else math.inf
        self.ended: list[tuple[SegmentRun, float, float]] = []
        """The segments that ended, each with its start and end [s]; summarised at the end."""
        self.failsafe_reason: str | None = None
        self.last_sample = -2
        self.made_ahead = hasattr(sensor, "upcoming")
        """The sensor makes its next sample ahead (the emulated one; a live source does not)."""
        self.quiet = False
        """This cycle had no sensor work: the next segment's run is made in such a cycle."""
        self.next_run: SegmentRun | None = None
        """The next segment's run, made ahead in a quiet cycle; begun when its segment starts."""
        self.k = 0
        self.index = 0
        self.segment_start = 0.0
        self.current: SegmentRun

    # -- segments ----------------------------------------------------------------------
    def start_segment(self, i: int, now: float, previous: Command | None) -> SegmentRun:
        """Start the plan's ``i``-th segment at ``now`` [s], the robot as last commanded."""
        ref = self.plan.segments[i]
        behavior = self.behaviors[i]
        run = self.next_run
        self.next_run = None
        if run is not None and run.segment is ref:
            run.begin(now, previous)
        else:
            run = SegmentRun(self.context, ref, behavior, now, previous)
        self.setting = self.settings[i]
        if self.failsafe_reason is not None:
            run.enter_failsafe(now)
        self.context.emit(
            "segment_start", now, ref.id, behavior=behavior.kind, controller=run.active_name
        )
        tool = ref.tool
        if tool is not None and tool.action in ("open", "close") and tool.width_after is not None:
            self.backend.gripper(tool.width_after)
            self.query.set_carrying(tool.action == "close")
        self.current = run
        self.segment_start = now
        return run

    # -- the steps of a cycle ----------------------------------------------------------
    def sense(self, t: float) -> tuple[SensorReading, float]:
        """The latest sensor reading and the robot-human distance [m] at ``t``."""
        ahead = getattr(self.sensor, "upcoming", None)  # a sample made ahead by an earlier read
        reading = self.sensor.read(t)
        self.context.reading = reading
        self.quiet = False
        if reading.sample != self.last_sample:
            self.query.set_capsules(reading.capsules)
            self.last_sample = reading.sample
            self.prediction.observe(reading)
            for observer in self.observers:
                observer.sample(t, reading)
        elif ahead is not None and ahead.sample > reading.sample:
            # its placements, off the cycle that gets it (quiet once they are all made)
            self.quiet = not self.query.prepare(ahead.capsules)
        else:
            self.quiet = not self.made_ahead  # else the read made a step of the next sample
        q = self.backend.read_state()
        distance = self.query.distance(q)
        self.predicted = (
            self.prediction.distance(self.setting, q, distance) if self.setting.active else None
        )
        return reading, distance

    def guard(self, t: float, reading: SensorReading, distance: float) -> None:
        """Hand control to the fail-safe on an emergency (once)."""
        if self.failsafe_reason is not None:
            return
        current = self.current
        cause = None
        robot_fault = self.backend.fault()  # the backend contract: link, feedback, robot state
        if t >= self.first_estop:
            cause = "emergency stop (estop event)"
        elif robot_fault is not None:
            cause = f"robot fault: {robot_fault}"
        elif reading.fault is not None:
            cause = f"sensor fault: {reading.fault}"
            self.context.emit("sensor_fault", t, current.segment.id, detail=reading.fault)
        elif not math.isfinite(distance) and len(reading.names) > 0:
            cause = "sensor fault: invalid separation"
        elif distance < current.distances.emergency and current.active_name != "allowed_contact":
            cause = (
                f"separation {distance:.3f} m below the emergency distance "
                f"{current.distances.emergency:g} m"
            )
        if cause is not None:
            self.failsafe_reason = cause
            self.context.emit("failsafe", t, current.segment.id, reason=cause)
            current.enter_failsafe(t)

    def confirm(self, t: float) -> str | None:
        """End a wait on the operator's confirmation; a reason to stop when none can come."""
        current = self.current
        if not current.is_wait or current.confirmed or self.failsafe_reason is not None:
            return None
        after = self.options.confirm_after
        if after is not None:
            if t >= self.segment_start + after - 1e-9:
                current.confirm(t)
        elif self.pending_confirms and self.pending_confirms[0] <= t:
            self.pending_confirms.pop(0)
            current.confirm(t)
        elif not self.pending_confirms:
            if self.options.wait_for_enter is None:
                return f"no confirmation left for wait '{current.segment.id}'"
            tool = current.segment.tool
            self.options.wait_for_enter((tool.message if tool else None) or current.segment.id)
            current.confirm(t)
        return None

    def act(self, t: float, distance: float) -> Command:
        """Costs, switching, the active controller, the motion; command the backend."""
        command = self.current.step(t, self.step, distance, self.predicted)
        self.backend.write_command(command.q, command.qd)
        self.alarm.update(t, self.current, distance)
        for observer in self.observers:
            observer.cycle(t, self.current, distance, command)
        return command

    def advance(self, t: float) -> tuple[Status, str] | None:
        """After a cycle: end the run or the segment; the run's end status if it ended."""
        current = self.current
        end = t + self.step
        if self.failsafe_reason is not None and current.follower.stopped:
            self.backend.stop()
            self.ended.append((current, self.segment_start, end))
            return "failsafe", self.failsafe_reason
        if current.done and self.backend.ready():  # the robot has completed the segment too
            current.finish(end)
            self.context.emit(
                "segment_end", end, current.segment.id, duration=round(end - self.segment_start, 4)
            )
            self.ended.append((current, self.segment_start, end))  # summarised in finish()
            self.index += 1
            if self.index >= len(self.plan.segments):
                return "completed", ""
            self.start_segment(self.index, end, current.follower.last)
        if t >= self.max_time:
            return "timeout", f"the run exceeded {self.max_time:g} s of simulated time"
        if self.quiet and self.next_run is None and self.index + 1 < len(self.plan.segments):
            # the next segment's run holds nothing that depends on when it starts: made here,
            # its start costs the cycle that ends this segment only a begin()
            following = self.index + 1
            self.next_run = SegmentRun(
                self.context, self.plan.segments[following], self.behaviors[following], None
            )
        return None

    def cycle(self, t: float) -> tuple[Status, str] | None:
        """One control cycle at time ``t`` [s]; the run's end status if it ended."""
        reading, distance = self.sense(t)
        self.guard(t, reading, distance)
        stalled = self.confirm(t)
        if stalled is not None:
            return "stalled", stalled
        self.act(t, distance)
        return self.advance(t)

    # -- the run -------------------------------------------------------------------------
    def execute(self) -> RunResult:
        """Run the tick loop to the end of the plan (or an emergency, timeout, Ctrl-C)."""
        controllers = {k for s in self.plan.segments for k in s.behavior.controllers}
        if controllers & {"replan", "reconnect"}:
            warm_up()
        self.backend.start(np.array(self.plan.robot.home))
        self.start_segment(0, 0.0, None)
        cycle_times = self.context.diagnostics.cycle_times
        ended: tuple[Status, str] | None = None
        live = getattr(self.sensor, "realtime", False)  # a live human source: wall clock too
        paced_from = time.perf_counter()  # pacing: cycle k starts at paced_from + k * step
        collecting = gc.isenabled()
        gc.disable()  # the garbage collector runs at set cycles, not wherever allocations add up
        try:
            while ended is None:
                began = time.perf_counter()  # diagnostics and pacing only
                if self.k % GC_EVERY == GC_EVERY - 1:  # in the cycle the recorder flushes:
                    gc.collect(_generation(self.k // GC_EVERY))  # young; older ones now and then
                ended = self.cycle(self.k * self.step)
                cycle_times.append(time.perf_counter() - began)
                self.k += 1
                self.context.cycle = self.k
                if ended is None and self.current.rested == self.k - 1:  # held cycles at once,
                    fast_forward(self, GC_EVERY - 1 - self.k % GC_EVERY)  # to the next collection
                if ended is None and self.backend.realtime and not live:
                    time.sleep(max(0.0, self.step - (time.perf_counter() - began)))
                elif ended is None and live:  # no drift against the tracker's clock
                    time.sleep(max(0.0, paced_from + self.k * self.step - time.perf_counter()))
        except KeyboardInterrupt:
            ended = "interrupted", "interrupted by the user (Ctrl-C)"
            self.backend.stop()
        except PlanningGuardExceeded as exc:
            reason = f"online planning guard: {exc}"
            self._failsafe_event(reason)
            ended = "failsafe", reason
        except Exception as exc:  # an internal error: the fail-safe ends the run
            reason = f"internal error: {type(exc).__name__}: {exc}"
            self._failsafe_event(reason, traceback=traceback.format_exc())
            ended = "failsafe", reason
        finally:
            if collecting:
                gc.enable()
        status, why = ended or ("failsafe", "internal error: the loop ended without a status")
        return self.finish(status, why)

    def _failsafe_event(self, reason: str, **fields: str) -> None:
        self.context.emit(
            "failsafe", self.k * self.step, self.current.segment.id, reason=reason, **fields
        )
        self.backend.stop()

    def finish(self, status: Status, reason: str) -> RunResult:
        """Write the summary; tell the observers; release the backend."""
        end_time = self.k * self.step
        current = self.current
        if status != "completed" and (not self.ended or self.ended[-1][0] is not current):
            self.ended.append((current, self.segment_start, end_time))
        # built here, off the control cycle: a segment's statistics no longer change once it ended
        summaries = [run.summary(start, end) for run, start, end in self.ended]
        events = self.context.events
        attempts = [e for e in events if e["type"] in ("replan", "reconnect")]
        latency = self.options.online_planning.latency
        summary = RunSummary(
            status=status,
            reason=reason,
            total_time=round(end_time, 4),
            nominal_time=round(self.nominal, 4),
            cycles=self.k,
            rate=self.options.rate,
            seed=self.options.seed,
            plan=PlanRef(
                task=self.plan.task.name, sha256=self.plan.content_sha256, seed=self.plan.seed
            ),
            behavior_overrides=dict(self.options.behaviors),
            confirm_after=self.options.confirm_after,
            sensor=_sensor_settings(self.sensor),
            segments=summaries,
            planning=PlanningSummary(
                attempts=len(attempts),
                failed=sum(1 for e in attempts if not e["ok"]),
                validity_checks=sum(e["validity_checks"] for e in attempts),
                simulated_time=round(sum(e["latency"] for e in attempts), 4),
                budget=self.options.planning_budget or "per segment",
                latency="model" if latency is None else latency,
            ),
            prediction=PredictionSummary.of(self.options.prediction, self.prediction.summary()),
        )
        self.context.emit("run_end", end_time, current.segment.id, status=status, reason=reason)
        for observer in self.observers:
            observer.finish(summary)
        self.backend.close()
        return RunResult(summary, events, self.context)


def _sensor_settings(sensor: Sensor) -> dict[str, Any]:
    options = getattr(sensor, "options", None)
    if isinstance(options, SensorOptions):
        return {
            "rate": options.rate,
            "noise": options.noise,
            "latency": options.latency,
            "stale_after": options.stale_after,
            "seed": options.seed,
        }
    return {"noise": sensor.noise}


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
    observers: list[RunObserver] = []
    if recorder is not None:
        observers.append(RecorderObserver(recorder))
    if on_cycle is not None:
        observers.append(LiveView(on_cycle))
    return OnlineRun(plan, robot, sensor, estops, confirms, backend, options, observers).execute()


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


__all__ = ["OnlineRun", "RunOptions", "RunResult", "run_plan", "simulate"]
