"""One segment's execution: costs, switching, the active controller, and the robot's motion."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from paci_cli.controllers import CONTROLLERS
from paci_cli.controllers.base import Controller, Situation
from paci_cli.formats.distances import SafetyDistances
from paci_cli.kin.planning import path_length
from paci_cli.plan.model import BehaviorRef, SegmentRef
from paci_cli.results.summary import SegmentSummary, Switch
from paci_cli.run.detours import Attempt, Problem
from paci_cli.run.follower import Command, Follower, Reference
from paci_cli.run.replanning import (
    AroundFailed,
    OnlinePlanning,
    Work,
    effective_inflation,
    first_clear_index,
    plan_around,
)

if TYPE_CHECKING:
    from paci_cli.run.context import RunContext

SWITCH_DWELL = 0.3
"""A controller stays active at least this long [s] before the logic switches again."""

SWITCH_MARGIN = 0.02
"""A challenger must be cheaper by this fraction of the active cost (plus 0.01) to take over."""

MIN_DISTANCE = 1e-3
"""Distances below this [m] count as this in the cost's C_dist / distance term."""

FAILURE_PENALTY = 1.0
"""Added to a controller's base cost for each of its failed planning attempts in a segment,
so that the next cheapest way (e.g. replan after reconnect failed) gets its turn."""


@dataclass
class SegmentStats:
    """What the summary reports of one segment."""

    stops: int = 0
    stopped_time: float = 0.0
    delay: float = 0.0
    switches: list[dict[str, Any]] = field(default_factory=list)
    used: list[str] = field(default_factory=list)
    min_separation: float = math.inf
    alerts: int = 0
    replans: int = 0
    reconnects: int = 0
    failed_plans: int = 0
    planning_time: float = 0.0
    """Simulated time spent planning online [s]."""


_REFERENCES: dict[int, tuple[object, Reference]] = {}


def reference_of(segment: SegmentRef) -> Reference:
    """The segment's trajectory as numpy arrays, converted once per trajectory object.

    The cache keeps the trajectory object alive beside its arrays, so an id is never reused
    for another trajectory while its entry exists.
    """
    tr = segment.trajectory
    cached = _REFERENCES.get(id(tr))
    if cached is not None and cached[0] is tr:
        return cached[1]
    reference = Reference(np.array(tr.t), np.array(tr.q), np.array(tr.qd), np.array(tr.qdd))
    if len(_REFERENCES) > 4096:
        _REFERENCES.clear()
    _REFERENCES[id(tr)] = (tr, reference)
    return reference


class SegmentRun:
    """Executes one plan segment (the tick loop calls :meth:`step` every cycle)."""

    def __init__(
        self,
        run: RunContext,
        segment: SegmentRef,
        behavior: BehaviorRef,
        start_time: float | None,
        previous: Command | None = None,
    ) -> None:
        self.run = run
        self.segment = segment
        self.behavior = behavior
        self.start_time = start_time
        self.distances: SafetyDistances = behavior.distances
        budget = run.planning_budget or behavior.replan_budget
        self._online = run.online_with(budget)
        self.original = reference_of(segment)
        self.follower = Follower(self.original, run.acceleration_limits)
        self.velocity_limits = run.velocity_limits * segment.velocity_scale
        self.acceleration_limits = run.acceleration_limits * segment.acceleration_scale
        self.controllers: dict[str, Controller] = {
            name: CONTROLLERS.get(name)(self) for name in behavior.controllers
        }
        self.stats = SegmentStats()
        self.costs: dict[str, float] = {}
        self._table = [
            (name, cost.base, cost.dist, cost.delay)
            for name, cost in ((n, behavior.costs[n]) for n in behavior.controllers)
        ]
        """(controller, C_base, C_dist, C_delay) of each controller of the behaviour."""
        self.failures: dict[str, int] = {}
        self.obstacle_stopped = False
        self.on_original = True
        self.failsafe = False
        self.plans = 0
        self.is_wait = segment.tool is not None and segment.tool.action == "wait"
        self.confirmed = False
        self.sensed = math.inf
        """The sensed separation of the current cycle [m] (decisions may use a predicted one)."""
        self.rested = -1
        """The index of the last cycle that kept the robot held the short way (:meth:`_rest`)."""
        initial = self._evaluate(math.inf, 0.0)
        self.active_name = min(initial, key=lambda k: initial[k])
        self.stats.used.append(self.active_name)
        if start_time is not None:
            self.begin(start_time, previous)

    def begin(self, start_time: float, previous: Command | None = None) -> None:
        """Start at ``start_time`` [s], the robot as last commanded (``previous``).

        A run made with ``start_time`` ``None`` (ahead of its start: nothing it holds depends
        on when it starts) starts here; the constructor calls it otherwise.
        """
        self.start_time = start_time
        if previous is not None:  # the follower's first cycles keep the limits relative to it
            self.follower.last = previous
        self.active_since = start_time
        self.controllers[self.active_name].initialise(start_time)

    @property
    def table(self) -> list[tuple[str, float, float, float]]:
        """(controller, C_base, C_dist, C_delay) of each controller of the behaviour, in order."""
        return self._table

    # -- services for the controllers ------------------------------------------------------
    def emit(self, kind: str, t: float, **fields: Any) -> None:
        """Record an event of this segment."""
        self.run.emit(kind, t, self.segment.id, **fields)

    @property
    def noise_allowance(self) -> float:
        """How much closer than a detour's inflation the sensed human may seem [m]."""
        return self.run.noise_allowance

    @property
    def online_planning(self) -> OnlinePlanning:
        """The online planner's settings (this segment's budget)."""
        return self._online

    def problem(self) -> Problem:
        """The robot's stop and the human as sensed now."""
        return Problem(self.follower.last.q.copy(), self.run.reading.capsules)

    def attempt(self, t: float, distance: float, reconnect: bool, trigger: str) -> Attempt:
        """Plan a detour from the current stop (see :mod:`paci_cli.run.replanning`).

        The detour is computed now; its simulated latency (from the work done) is when the
        controller may start following it.
        """
        run = self.run
        problem = self.problem()
        start = problem.start
        # the detour keeps its clearance from the human as sensed (a predicted separation is
        # smaller: shrinking the inflation to it would let each detour come closer)
        inflation = effective_inflation(self.distances.inflation, max(distance, self.sensed))
        self.plans += 1
        seed = run.plan_seed(self.segment.index, self.plans)
        kind = "reconnect" if reconnect else "replan"
        goal = self.original.q[-1]
        tail = None
        began = time.perf_counter()  # diagnostics only: never part of a result
        detour = None
        reason = ""
        scan = 0
        try:
            if reconnect:
                path = self.original.q
                here = self._original_index(start)
                k, scan = first_clear_index(
                    run.robot, run.static, problem.capsules, inflation, path, here
                )
                if k is None:
                    raise AroundFailed("the rest of the original path stays blocked", Work(scan, 0))
                goal, tail = path[k], path[k:]
            detour = plan_around(
                run.robot,
                run.static,
                problem.capsules,
                inflation,
                start,
                goal,
                tail,
                self.velocity_limits,
                self.acceleration_limits,
                seed,
                run.step,
                self._online,
            )
            work = Work(detour.work.checks + scan, detour.work.gridpoints)
        except AroundFailed as exc:
            reason = str(exc)
            work = Work(exc.work.checks + scan, exc.work.gridpoints)
        run.diagnostics.planning.append((kind, detour is not None, time.perf_counter() - began))
        run.diagnostics.planned_cycles.append(run.cycle)
        latency = run.planning_latency(work)
        return Attempt(kind, trigger, t, detour, reason, work, latency, problem)

    def adopt(self, attempt: Attempt, t: float) -> None:
        """Record a finished attempt; follow its detour from now when it found one."""
        run = self.run
        self.stats.planning_time += attempt.latency
        fields: dict[str, Any] = {
            "ok": attempt.detour is not None,
            "trigger": attempt.trigger,
            "started": round(attempt.started, 4),
            "latency": round(attempt.latency, 4),
            "validity_checks": attempt.work.checks,
            "gridpoints": attempt.work.gridpoints,
        }
        detour = attempt.detour
        if detour is None:
            self.stats.failed_plans += 1
            self.failures[attempt.kind] = self.failures.get(attempt.kind, 0) + 1
            self.emit(attempt.kind, t, **fields, reason=attempt.reason)
            return
        run.detours.append(
            (self.segment.id, attempt.problem.capsules, detour.inflation, detour.reference.q)
        )
        if attempt.kind == "reconnect":
            self.stats.reconnects += 1
        else:
            self.stats.replans += 1
        ref = detour.reference
        around = ref.q if math.isinf(detour.rejoin_time) else ref.q[ref.t <= detour.rejoin_time]
        self.emit(
            attempt.kind,
            t,
            **fields,
            inflation=round(detour.inflation, 4),
            duration=round(ref.duration, 3),
            length=round(path_length(around), 4),
        )
        self.follower = Follower(detour.reference, run.acceleration_limits, self.follower.last)
        self.on_original = False

    def _original_index(self, q: Any) -> int:
        """Where on the original path the robot is (nearest sample once it left the path)."""
        if self.on_original:
            return int(np.searchsorted(self.original.t, self.follower.tau, side="left"))
        return int(np.argmin(np.linalg.norm(self.original.q - q, axis=1)))

    # -- the cycle -------------------------------------------------------------------------
    def _evaluate(self, distance: float, delay: float) -> dict[str, float]:
        """Each controller's cost: paper Eq. 1 plus the failure penalty.

        The arithmetic of :meth:`CostRef.evaluate` inlined: C_base + C_dist / d + C_delay · delay
        (+ the penalty, ``1.0 * 0`` = +0.0 for a controller that never failed).
        """
        floor = MIN_DISTANCE if distance < MIN_DISTANCE else distance  # max(distance, MIN)
        inverse = 0.0 if math.isinf(distance) else 1.0 / floor
        failures = self.failures
        if failures:
            self.costs = {
                name: base
                + dist * inverse
                + per_delay * delay
                + FAILURE_PENALTY * failures.get(name, 0)
                for name, base, dist, per_delay in self._table
            }
        else:
            self.costs = {
                name: base + dist * inverse + per_delay * delay + 0.0
                for name, base, dist, per_delay in self._table
            }
        return self.costs

    def enter_failsafe(self, t: float) -> None:
        """Fail-safe overrides the behaviour: stop within the limits; no switching after."""
        if self.failsafe:
            return
        from paci_cli.controllers.fail_safe import FailSafe

        self.controllers[self.active_name].terminate(t)
        self.failsafe = True
        self.controllers["fail_safe"] = FailSafe(self)
        self.controllers["fail_safe"].initialise(t)
        previous = self.active_name
        self.active_name = "fail_safe"
        self.stats.used.append("fail_safe")
        self.stats.switches.append({"time": round(t, 4), "from": previous, "to": "fail_safe"})

    def _challenger(self, t: float) -> str | None:
        """The controller the switching logic hands over to at ``t`` [s], if any (no change)."""
        if self.failsafe:
            return None
        active = self.active_name
        costs = self.costs
        best = min(costs, key=costs.__getitem__)
        if best == active or t - self.active_since < SWITCH_DWELL:
            return None
        if self.controllers[active].committed:  # following its own detour: let it finish
            return None
        if self.controllers[active].blocked and not self.controllers[best].reacts:
            return None  # held for an obstacle: resume by the holding controller's own rule
        current = costs[active]
        if costs[best] >= current - (SWITCH_MARGIN * abs(current) + 0.01):
            return None
        return best

    def _switch(self, t: float) -> None:
        best = self._challenger(t)
        if best is None:
            return
        active = self.active_name
        current = self.costs[active]
        self.controllers[active].terminate(t)
        self.controllers[best].initialise(t)
        self.active_name = best
        self.active_since = t
        if best not in self.stats.used:
            self.stats.used.append(best)
        switch = {
            "time": round(t, 4),
            "from": active,
            "to": best,
            "cost_from": round(current, 4),
            "cost_to": round(self.costs[best], 4),
        }
        self.stats.switches.append(switch)
        self.emit("switch", t, **{k: v for k, v in switch.items() if k != "time"})

    def confirm(self, t: float) -> None:
        """The operator confirmed (ENTER): a wait ends."""
        self.confirmed = True
        self.emit("confirm", t)

    @property
    def done(self) -> bool:
        """The segment has reported completion."""
        if self.is_wait:
            return self.confirmed
        return self.follower.done

    def step(self, t: float, dt: float, distance: float, predicted: float | None = None) -> Command:
        """One control cycle: costs, switching, the active controller, the motion.

        ``distance`` is the sensed separation [m]; ``predicted``, when given, the minimum
        separation over the segment's prediction horizon [m], which the costs and the
        controllers then decide on (docs/prediction.md).
        """
        stats = self.stats
        if predicted is None and self.follower.still and self.run.shortcut_rest:
            command = self._rest(t, dt, distance)
            if command is not None:
                return command
        if distance < stats.min_separation:  # min(stats.min_separation, distance)
            stats.min_separation = distance
        sensed, distance = distance, (distance if predicted is None else predicted)
        self.sensed = sensed
        self._evaluate(distance, stats.delay)
        self._switch(t)
        controller = self.controllers[self.active_name]
        if controller.committed:  # a detour is checked against the human it was planned around
            distance = sensed
        situation = Situation(t, distance, stats.delay, self.follower.stopped)
        target = controller.update(situation)
        follower = self.follower  # after the update: a detour adopted now is followed now
        command = follower.step(dt, target)
        at_rest = follower.stopped and not follower.done
        if at_rest and controller.blocked:
            stats.delay += dt
            stats.stopped_time += dt
            if not self.obstacle_stopped:
                self.obstacle_stopped = True
                stats.stops += 1
                shown = None if math.isinf(sensed) else round(sensed, 4)
                if predicted is None:
                    self.emit("stop", t, controller=self.active_name, distance=shown)
                else:
                    ahead = None if math.isinf(predicted) else round(predicted, 4)
                    self.emit(
                        "stop", t, controller=self.active_name, distance=shown, predicted=ahead
                    )
        elif self.obstacle_stopped and not at_rest:
            self.obstacle_stopped = False
            self.emit("resume", t, controller=self.active_name)
        return command

    def _rest(self, t: float, dt: float, distance: float) -> Command | None:
        """:meth:`step` for a robot at rest that stays so, or ``None`` when it may not.

        When no switch is due and the active controller promises to change nothing
        (:meth:`Controller.resting`), the controller's update and the follower's step are
        skipped: the follower would give its last command again (a fixed point), so the
        cycle has the outcome of a full step. What is done before ``None`` is returned, the
        full step does again with the same values.
        """
        stats = self.stats
        if distance < stats.min_separation:  # min(stats.min_separation, distance)
            stats.min_separation = distance
        self.sensed = distance
        self._evaluate(distance, stats.delay)
        if self._challenger(t) is not None:
            return None
        controller = self.controllers[self.active_name]
        if not controller.resting(Situation(t, distance, stats.delay, True)):
            return None
        if controller.blocked:
            if not self.obstacle_stopped:
                return None  # the first cycle held: the full step reports the stop
            stats.delay += dt
            stats.stopped_time += dt
        self.run.diagnostics.rested_cycles += 1
        self.rested = self.run.cycle
        return self.follower.last

    def hold(self, dt: float, count: int) -> None:
        """Run ``count`` held cycles of ``dt`` [s] at once (:mod:`paci_cli.run.hold`).

        The statistics advance by the same additions as ``count`` cycles of :meth:`_rest`;
        the costs are the last cycle's.
        """
        stats = self.stats
        if self.controllers[self.active_name].blocked:
            for _ in range(count - 1):
                stats.delay += dt
                stats.stopped_time += dt
            self._evaluate(self.sensed, stats.delay)
            stats.delay += dt
            stats.stopped_time += dt
        else:
            self._evaluate(self.sensed, stats.delay)
        self.run.diagnostics.rested_cycles += count
        self.rested += count

    def finish(self, t: float) -> None:
        """Terminate the active controller at the segment's end."""
        self.controllers[self.active_name].terminate(t)

    def summary(self, start: float, end: float) -> SegmentSummary:
        """What summary.json reports of this segment, which ran from ``start`` to ``end`` [s]."""
        s = self.stats
        ref = self.segment
        return SegmentSummary(
            id=ref.id,
            index=ref.index,
            kind=ref.kind,
            behavior=self.behavior.kind,
            reaction_distance=self.distances.reaction,
            inflation_radius=self.distances.inflation,
            stop_distance=round(stop_distance(self.behavior), 4),
            start=round(start, 4),
            end=round(end, 4),
            duration=round(end - start, 4),
            nominal_duration=ref.nominal_duration,
            stops=s.stops,
            stopped_time=round(s.stopped_time, 4),
            delay=round(s.delay, 4),
            switches=[Switch.model_validate(w) for w in s.switches],
            controllers_used=list(s.used),
            min_separation=None if math.isinf(s.min_separation) else round(s.min_separation, 4),
            alerts=s.alerts,
            replans=s.replans,
            reconnects=s.reconnects,
            failed_plans=s.failed_plans,
            planning_time=round(s.planning_time, 4),
            replan_budget=self._online.budget,
        )


def stop_distance(behavior: BehaviorRef) -> float:
    """The separation at which a segment with this behaviour stops for an obstacle [m].

    Stop and go stops at the reaction distance t. When the cheapest controller with nobody
    near does not react to obstacles (``alert``, in robot_trajectory_non_restrictive), the
    robot keeps moving until the switching logic hands over to stop and go, at the separation
    where stop and go becomes cheaper by the switching margin — or at t, if that is farther.
    """
    t = behavior.reaction_distance
    costs = behavior.costs
    if "stop_and_go" not in costs:
        return 0.0
    first = min(behavior.controllers, key=lambda name: costs[name].base)
    if CONTROLLERS.get(first).reacts or first == "stop_and_go":
        return t
    a, s = costs[first], costs["stop_and_go"]
    # a.base + a.dist/d, less the margin, must drop below s.base + s.dist/d
    slope = (1.0 - SWITCH_MARGIN) * a.dist - s.dist
    gap = s.base + 0.01 - (1.0 - SWITCH_MARGIN) * a.base
    if slope <= 0.0:
        return 0.0  # stop and go never becomes cheaper: the segment does not stop
    if gap <= 0.0:
        return t
    return min(t, slope / gap)
