"""One execution of a sweep: the chosen segments of a plan, at one grid point, with one seed.

An execution is a pure function of its :class:`Job` (plan file, segments, human, sensor, grid
point, seed): the same job gives the same row on any executor, process or machine. Plans and
traces are loaded once per worker process. Every execution gives a row, whatever its end:
``completed``, ``failsafe``, ``timeout``, ``stalled`` (a wait without a confirmation) or
``failed`` (the run broke: an internal error), with the reason.
"""

from __future__ import annotations

import functools
import hashlib
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from paci_cli.errors import Diagnostic, UserError
from paci_cli.human.prediction.separation import PredictionOverride
from paci_cli.human.sensor import SensorOptions
from paci_cli.human.synth import Obstruction
from paci_cli.plan.model import CostRef, Plan
from paci_cli.sweep.grid import cost_overrides, distances_of

if TYPE_CHECKING:
    from paci_cli.human.trace import HumanTrace
    from paci_cli.kin.robot import RobotModel
    from paci_cli.run.segment import SegmentRun

STATUSES = ("completed", "failsafe", "timeout", "stalled", "failed")
"""Every status a row can have."""

OUTCOME_COLUMNS = (
    "status",
    "reason",
    "execution_time",
    "min_separation",
    "stops",
    "first_stop_time",
    "first_stop_separation",
    "stopped_time",
    "switches",
    "attempts",
    "replans",
    "reconnects",
    "failed_plans",
    "planning_time",
    "validity_checks",
    "detour_time",
    "detour_length",
    "alert_time",
)
"""What a row reports of its execution, after point, repeat, seed and the parameters."""


class AlertClock:
    """Counts the control cycles whose sensed separation is inside the alert distance.

    Called by the online loop every cycle (``simulate(on_cycle=...)``); ``total`` [s] is the
    time inside, whatever the behaviour (the alarm itself sounds only where a behaviour has
    the ``alert`` controller).
    """

    def __init__(self, step: float) -> None:
        self.step = step
        self.cycles = 0

    def __call__(self, t: float, segment: SegmentRun, distance: float) -> None:
        """One cycle at ``t`` [s] with separation ``distance`` [m] in ``segment``."""
        if distance <= segment.distances.alert:
            self.cycles += 1

    def held(self, times: list[float], segment: SegmentRun, distance: float) -> None:
        """The cycles at ``times`` [s], all with separation ``distance`` [m], at once."""
        if distance <= segment.distances.alert:
            self.cycles += len(times)

    @property
    def total(self) -> float:
        """Time inside the alert distance [s]."""
        return self.cycles * self.step


@dataclass(frozen=True)
class Scenario:
    """What every execution of a sweep shares.

    Attributes:
        plan: the plan file.
        segments: ids of the segments to execute, in plan order.
        trace: a trace file (times relative to the first executed segment's start), or
        obstruction: a forearm across one of them (see ``paci trace``); neither: nobody.
        sensor: the emulated sensor (its seed is replaced by each execution's).
        rate: control rate [Hz].
        confirm_after: the emulated operator confirms a wait this long after it starts [s].
        planning_budget: validity checks per online planning attempt; None: the plan's.
        planning_latency: simulated duration of an attempt [s]; None: the robot's model.
        prediction: ``--predict`` / ``--horizon`` (a swept ``horizon`` replaces the latter).
    """

    plan: str
    segments: tuple[str, ...]
    trace: str | None = None
    obstruction: Obstruction | None = None
    sensor: SensorOptions = field(default_factory=SensorOptions)
    rate: float = 100.0
    confirm_after: float = 2.0
    planning_budget: int | None = None
    planning_latency: float | None = None
    prediction: PredictionOverride | None = None


def prediction_at(scenario: Scenario, values: dict[str, float]) -> PredictionOverride | None:
    """The prediction of one grid point: the scenario's, its horizon swept if ``horizon`` is."""
    prediction = scenario.prediction
    if "horizon" not in values:
        return prediction
    return PredictionOverride(prediction.predictor if prediction else None, values["horizon"])


@dataclass(frozen=True)
class Job:
    """One execution: a grid point (index and values), a repeat number and its seed."""

    scenario: Scenario
    point: int
    values: dict[str, float] = field(hash=False)
    repeat: int
    seed: int


def job_seed(base: int, point: int, repeat: int) -> int:
    """The seed of one execution, from the sweep's seed (stable across executors)."""
    digest = hashlib.sha256(f"sweep:{base}:{point}:{repeat}".encode()).digest()
    return int.from_bytes(digest[:4], "little") % 2_000_000_000


def subplan(plan: Plan, segments: tuple[str, ...]) -> Plan:
    """The plan restricted to ``segments`` (in plan order), starting where the first starts."""
    ids = [s.id for s in plan.segments]
    missing = [s for s in segments if s not in ids]
    if missing or not segments:
        raise UserError(
            f"no segment {missing[0]!r}" if missing else "no segment",
            [
                Diagnostic("--segment", 0, 0, "sweep-grid", f"the plan has no segment {m!r}")
                for m in missing
            ]
            or [Diagnostic("--segment", 0, 0, "sweep-grid", "give at least one --segment")],
        )
    chosen = [s for s in plan.segments if s.id in segments]
    indices = [ids.index(s.id) for s in chosen]
    if indices != list(range(indices[0], indices[0] + len(indices))):
        raise UserError(
            "segments not consecutive",
            [
                Diagnostic(
                    "--segment",
                    0,
                    0,
                    "sweep-grid",
                    "the swept segments must follow each other in the plan",
                )
            ],
        )
    home = list(chosen[0].trajectory.q[0])
    robot = plan.robot.model_copy(update={"home": home})
    segs = [s.model_copy(update={"index": k}) for k, s in enumerate(chosen)]
    return plan.model_copy(update={"segments": segs, "robot": robot})


def at_point(plan: Plan, values: dict[str, float], grid: Any = None) -> Plan:
    """The plan with the grid point's distances and costs in every segment's behaviour.

    Raises:
        UserError: the point gives a segment distances a task file would refuse.
    """
    costs = cost_overrides(values)
    out = []
    for segment in plan.segments:
        b = segment.behavior
        d = distances_of(values, b.distances, grid)
        table = dict(b.costs)
        for controller, terms in costs.items():
            if controller not in table:
                continue
            current = table[controller]
            table[controller] = CostRef(
                base=terms.get("base", current.base),
                dist=terms.get("dist", current.dist),
                delay=terms.get("delay", current.delay),
            )
        behavior = b.model_copy(
            update={
                "reaction_distance": d.reaction,
                "inflation_radius": d.inflation,
                "emergency_distance": d.emergency,
                "alert_distance": d.alert,
                "costs": table,
            }
        )
        out.append(segment.model_copy(update={"behavior": behavior}))
    return plan.model_copy(update={"segments": out})


@functools.lru_cache(maxsize=8)
def prepare(scenario: Scenario) -> tuple[Plan, RobotModel, HumanTrace]:
    """The scenario's plan (restricted to its segments), robot and trace, once per process."""
    from paci_cli.human.synth import synthesize
    from paci_cli.human.trace import load_trace, trace_from_rows
    from paci_cli.plan.io import read_plan
    from paci_cli.plan.robot import robot_for_plan

    plan = read_plan(Path(scenario.plan))
    robot = robot_for_plan(plan, scenario.plan)
    part = subplan(plan, scenario.segments)
    if scenario.trace is not None:
        trace = load_trace(Path(scenario.trace))
    else:
        rows = synthesize(part, robot, scenario.obstruction, confirm_after=scenario.confirm_after)
        trace = trace_from_rows(rows)
    return part, robot, trace


_AT_POINT: dict[tuple[int, tuple[tuple[str, float], ...]], tuple[Plan, Plan]] = {}


def plan_at(base: Plan, values: dict[str, float]) -> Plan:
    """:func:`at_point` of ``base``, made once per grid point in a process.

    The repeats of a point share it (a run never changes its plan). The cache keeps ``base``
    alive beside each entry, so an id is never reused for another plan while it exists.
    """
    key = (id(base), tuple(values.items()))
    cached = _AT_POINT.get(key)
    if cached is not None and cached[0] is base:
        return cached[1]
    plan = at_point(base, values)
    if len(_AT_POINT) > 256:
        _AT_POINT.clear()
    _AT_POINT[key] = (base, plan)
    return plan


def execute(job: Job) -> dict[str, Any]:
    """Run one execution and return its results row (every ending gives one)."""
    from paci_cli.run.loop import RunOptions, simulate
    from paci_cli.run.replanning import OnlinePlanning

    scenario = job.scenario
    base, robot, trace = prepare(scenario)
    options = RunOptions(
        rate=scenario.rate,
        seed=job.seed,
        confirm_after=scenario.confirm_after,
        online_planning=OnlinePlanning(latency=scenario.planning_latency),
        planning_budget=scenario.planning_budget,
        prediction=prediction_at(scenario, job.values),
    )
    head: dict[str, Any] = {
        "point": job.point,
        "repeat": job.repeat,
        "seed": job.seed,
        **{k: round(v, 6) for k, v in job.values.items()},
    }
    try:
        clock = AlertClock(1.0 / scenario.rate)
        result = simulate(
            plan_at(base, job.values),
            robot,
            trace,
            scenario.sensor.with_seed(job.seed),
            options,
            on_cycle=clock,
        )
    except (KeyboardInterrupt, UserError):
        raise
    except Exception as exc:  # the execution broke: a row that says so, not a lost row
        return {**head, **failed_outcome(f"{type(exc).__name__}: {exc}")}
    if result.status == "interrupted":  # Ctrl-C inside the run: not a finished execution
        raise KeyboardInterrupt
    summary = result.summary.model_dump(mode="json", by_alias=True)
    row = {**head, **outcome(result.status, summary, result.events)}
    return {**row, "alert_time": round(clock.total, 4)}


def failed_outcome(reason: str) -> dict[str, Any]:
    """The outcome columns of an execution that broke before it could report."""
    return {
        "status": "failed",
        "reason": reason,
        **{k: math.nan for k in OUTCOME_COLUMNS[2:]},
    }


def outcome(status: str, summary: dict[str, Any], events: list[dict[str, Any]]) -> dict[str, Any]:
    """The outcome columns of a run, from its summary and events.

    Args:
        status: the run's status.
        summary: the run summary (as in summary.json).
        events: the run's events (as in events.jsonl).
    """
    reason = str(summary.get("reason", "") or "")
    if status == "failsafe" and reason.startswith("internal error"):
        status = "failed"
    segments = summary["segments"]
    separations = [s["min_separation"] for s in segments if s["min_separation"] is not None]
    stops = [e for e in events if e.get("type") == "stop"]
    first = stops[0] if stops else None
    attempts = [e for e in events if e.get("type") in ("replan", "reconnect")]
    detour = sum(float(e.get("duration", 0.0)) for e in attempts if e.get("ok"))
    first_distance = first.get("distance") if first is not None else None
    return {
        "status": status,
        "reason": reason,
        "execution_time": round(sum(s["duration"] for s in segments), 4),
        "min_separation": round(min(separations), 5) if separations else math.nan,
        "stops": sum(s["stops"] for s in segments),
        "first_stop_time": round(float(first["time"]), 4) if first is not None else math.nan,
        "first_stop_separation": round(float(first_distance), 5)
        if first_distance is not None
        else math.nan,
        "stopped_time": round(sum(s["stopped_time"] for s in segments), 4),
        "switches": sum(len(s["switches"]) for s in segments),
        "attempts": len(attempts),
        "replans": sum(s["replans"] for s in segments),
        "reconnects": sum(s["reconnects"] for s in segments),
        "failed_plans": sum(s["failed_plans"] for s in segments),
        "planning_time": round(sum(float(e.get("latency", 0.0)) for e in attempts), 4),
        "validity_checks": sum(int(e.get("validity_checks", 0)) for e in attempts),
        "detour_time": round(detour, 4),
        "detour_length": round(
            sum(float(e.get("length", 0.0)) for e in attempts if e.get("ok")), 4
        ),
    }
