"""One execution of a sweep: the chosen segments of a plan, at one grid point, with one seed.

An execution is a pure function of its :class:`Job` (plan file, segments, human, grid point,
seed): the same job gives the same row on any executor, process or machine. Plans and traces
are loaded once per worker process.
"""

from __future__ import annotations

import functools
import hashlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from paci_cli.errors import Diagnostic, UserError
from paci_cli.human.synth import Obstruction
from paci_cli.plan.model import CostRef, Plan
from paci_cli.sweep.grid import cost_overrides, distances_of

ROW_COLUMNS = (
    "point",
    "repeat",
    "seed",
    "status",
    "execution_time",
    "min_separation",
    "stops",
    "switches",
    "replans",
    "reconnects",
    "failed_plans",
)


@dataclass(frozen=True)
class Scenario:
    """What every execution of a sweep shares.

    Attributes:
        plan: the plan file.
        segments: ids of the segments to execute, in plan order.
        trace: a trace file (times relative to the first executed segment's start), or
        obstruction: a forearm across one of them (see ``paci trace``); neither: nobody.
        sensor_rate [Hz], sensor_noise [m], sensor_latency [s], rate [Hz], confirm_after [s].
    """

    plan: str
    segments: tuple[str, ...]
    trace: str | None = None
    obstruction: Obstruction | None = None
    sensor_rate: float = 5.0
    sensor_noise: float = 0.01
    sensor_latency: float = 0.0
    rate: float = 100.0
    confirm_after: float = 2.0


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
    if missing:
        raise UserError(
            f"no segment {missing[0]!r}",
            [
                Diagnostic("--segment", 0, 0, "sweep-grid", f"the plan has no segment {m!r}")
                for m in missing
            ],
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


def at_point(plan: Plan, values: dict[str, float]) -> Plan:
    """The plan with the grid point's distances and costs in every segment's behaviour."""
    costs = cost_overrides(values)
    out = []
    for segment in plan.segments:
        b = segment.behavior
        base = {
            "reaction": b.reaction_distance,
            "inflation": b.inflation_radius,
            "emergency": b.emergency_distance,
            "alert": b.alert_distance,
        }
        d = distances_of(values, base)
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
                "reaction_distance": d["reaction"],
                "inflation_radius": d["inflation"],
                "emergency_distance": d["emergency"],
                "alert_distance": d["alert"],
                "costs": table,
            }
        )
        out.append(segment.model_copy(update={"behavior": behavior}))
    return plan.model_copy(update={"segments": out})


@functools.lru_cache(maxsize=8)
def prepare(scenario: Scenario) -> tuple[Plan, Any, Any]:
    """The scenario's plan (restricted to its segments), robot and trace, once per process."""
    from paci_cli.api import read_plan, robot_for_plan
    from paci_cli.human.synth import synthesize
    from paci_cli.human.trace import load_trace, trace_from_rows

    plan = read_plan(Path(scenario.plan))
    robot = robot_for_plan(plan, scenario.plan)
    part = subplan(plan, scenario.segments)
    if scenario.trace is not None:
        trace = load_trace(Path(scenario.trace))
    else:
        rows = synthesize(part, robot, scenario.obstruction, confirm_after=scenario.confirm_after)
        trace = trace_from_rows(rows)
    return part, robot, trace


def execute(job: Job) -> dict[str, Any]:
    """Run one execution and return its results row."""
    from paci_cli.human.sensor import SensorOptions
    from paci_cli.run.loop import RunOptions, simulate

    scenario = job.scenario
    base, robot, trace = prepare(scenario)
    sensing = SensorOptions(
        rate=scenario.sensor_rate,
        noise=scenario.sensor_noise,
        latency=scenario.sensor_latency,
        seed=job.seed,
    )
    options = RunOptions(rate=scenario.rate, seed=job.seed, confirm_after=scenario.confirm_after)
    result = simulate(at_point(base, job.values), robot, trace, sensing, options)
    if result.status == "interrupted":  # Ctrl-C inside the run: not a finished execution
        raise KeyboardInterrupt
    segments = result.summary.model_dump(by_alias=True)["segments"]
    separations = [s["min_separation"] for s in segments if s["min_separation"] is not None]
    row: dict[str, Any] = {
        "point": job.point,
        "repeat": job.repeat,
        "seed": job.seed,
        **{k: round(v, 6) for k, v in job.values.items()},
        "status": result.status,
        "execution_time": round(sum(s["duration"] for s in segments), 4),
        "min_separation": round(min(separations), 5) if separations else float("nan"),
        "stops": sum(s["stops"] for s in segments),
        "switches": sum(len(s["switches"]) for s in segments),
        "replans": sum(s["replans"] for s in segments),
        "reconnects": sum(s["reconnects"] for s in segments),
        "failed_plans": sum(s["failed_plans"] for s in segments),
    }
    return row


def tcp_speed_profile(plan: Plan, robot: Any) -> tuple[float, float]:
    """Largest tool speed [m/s] over the plan and the longest joint stopping time there [s]."""
    best_speed, stop_time = 0.0, 0.0
    accel = np.array(plan.robot.limits.acceleration)
    for segment in plan.segments:
        q = np.array(segment.trajectory.q)
        qd = np.array(segment.trajectory.qd)
        if len(q) < 2:
            continue
        positions = np.array([robot.tool_pose(x).translation for x in q[:: max(1, len(q) // 100)]])
        dt = segment.trajectory.step * max(1, len(q) // 100)
        speed = float(np.max(np.linalg.norm(np.diff(positions, axis=0), axis=1) / dt))
        best_speed = max(best_speed, speed)
        stop_time = max(stop_time, float(np.max(np.abs(qd) / accel)))
    return best_speed, stop_time
