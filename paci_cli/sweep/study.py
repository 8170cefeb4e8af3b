"""A parameter study: a plan's segments over a grid, every execution a row, then the summary.

:func:`run_study` checks everything before the first execution (the plan, the segments, the
grid and its size, every grid point's distances, the human, the resume folder), writes
``manifest.json``, runs the jobs on an executor (rows appended as they finish), then rewrites
``results.csv`` in order and writes ``summary.csv`` and the plot (through a
:class:`~paci_cli.sweep.finisher.Finisher`, whose helper process prepares the plotting while
the sweep starts). Interrupted, it keeps every finished row and writes the summary of what is
done.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from paci_cli.errors import Diagnostic, UserError
from paci_cli.human.prediction.separation import PredictionOverride
from paci_cli.human.sensor import SensorOptions
from paci_cli.human.synth import Obstruction
from paci_cli.sweep import manifest
from paci_cli.sweep.execution import OUTCOME_COLUMNS, Job, Scenario, at_point, job_seed
from paci_cli.sweep.executors import Executor, InProcess
from paci_cli.sweep.finisher import Finisher, FinishRequest
from paci_cli.sweep.grid import Grid, distances_of
from paci_cli.sweep.results import Expected, ResultsFile
from paci_cli.sweep.separation import (
    SeparationDistance,
    SeparationParameters,
    margin_columns,
    protective_distance,
    robot_motion,
)

MAX_EXECUTIONS = 200_000
"""Most executions (points × repeats) a sweep may have."""

RowCallback = Callable[[dict[str, Any], int, int], None]


@dataclass(frozen=True)
class SweepOptions:
    """What a parameter study runs.

    Attributes:
        segments: ids of the (consecutive) segments to execute.
        grid: the ``--grid`` values (``NAME=START:STOP:N`` or ``NAME=V1,V2,...``).
        repeats: executions per grid point.
        seed: seed of the sweep (each execution's seed derives from it).
        human: a trace file (times from the first swept segment's start), or
        obstruction: the synthetic forearm; neither: nobody.
        sensor: the emulated sensor (rate, noise, latency, stale-after).
        rate: control rate [Hz].
        confirm_after: the emulated operator confirms a wait this long after it starts [s].
        separation: the inputs of the ISO/TS 15066 S_p.
        planning_budget: validity checks per online planning attempt; None: the plan's.
        planning_latency: simulated duration of an attempt [s]; None: the robot's model.
        resume: keep the rows already in the folder (which must be of this very sweep).
        prediction: ``--predict`` / ``--horizon`` for every swept segment; None: the plan's.
    """

    segments: tuple[str, ...]
    grid: tuple[str, ...] = ()
    repeats: int = 20
    seed: int = 0
    human: Path | None = None
    obstruction: Obstruction | None = None
    sensor: SensorOptions = field(default_factory=SensorOptions)
    rate: float = 100.0
    confirm_after: float = 2.0
    separation: SeparationParameters = field(default_factory=SeparationParameters)
    planning_budget: int | None = None
    planning_latency: float | None = None
    resume: bool = False
    prediction: PredictionOverride | None = None


@dataclass
class SweepResult:
    """The outcome of a sweep: the summary per grid point, the files written, S_p."""

    summary: list[dict[str, Any]]
    files: list[Path]
    executed: int
    skipped: int
    separation: SeparationDistance

    @property
    def separation_terms(self) -> dict[str, float]:
        """S_p and its terms and inputs by name [m, s, m/s]."""
        return {"s_p": self.separation.total, **asdict(self.separation)}


def _refuse(option: str, message: str) -> UserError:
    return UserError(message, [Diagnostic(option, 0, 0, "sweep-grid", message)])


def run_study(
    plan_path: Path,
    out: Path,
    options: SweepOptions,
    executor: Executor | None = None,
    on_row: RowCallback | None = None,
) -> SweepResult:
    """Run a parameter study and write results, summary, manifest and plot into ``out``.

    Args:
        plan_path: the compiled plan.
        out: the sweep folder.
        options: what to run.
        executor: where the executions run (default: this process).
        on_row: called after each row with (row, done, total).

    Raises:
        UserError: a bad plan, segment, grid, grid point, human or resume folder; nothing
            runs then.
    """
    with Finisher() as finisher:  # its helper imports the plotting while the sweep starts
        return _study(plan_path, out, options, executor, on_row, finisher)


def _study(
    plan_path: Path,
    out: Path,
    options: SweepOptions,
    executor: Executor | None,
    on_row: RowCallback | None,
    finisher: Finisher,
) -> SweepResult:
    """:func:`run_study`, its summary and plot written by ``finisher``."""
    from paci_cli.plan.io import read_plan
    from paci_cli.plan.robot import robot_for_plan
    from paci_cli.sweep.execution import prepare, subplan

    if options.repeats < 1:
        raise _refuse("--repeats", "--repeats must be >= 1")
    if out.exists() and not out.is_dir():
        raise _refuse("--out", f"--out {out}: this is a file, not a folder")
    grid = Grid.parse(list(options.grid))
    total_runs = grid.size * options.repeats
    if total_runs > MAX_EXECUTIONS:
        raise _refuse(
            "--repeats",
            f"{grid.size} grid points × {options.repeats} repeats = {total_runs} executions; "
            f"a sweep runs at most {MAX_EXECUTIONS}",
        )
    plan = read_plan(plan_path, str(plan_path))
    robot = robot_for_plan(plan, str(plan_path))
    part = subplan(plan, tuple(options.segments))
    points = grid.points()
    for values in points:
        at_point(part, values, grid)  # refuses what a task file refuses, before anything runs
    _check_costs(part, grid)
    _check_horizon(part, grid, options.prediction)
    if options.human is not None and options.obstruction is not None:
        raise _refuse("--human", "give --human or --obstruct, not both")
    speed, stop_time = robot_motion(part, robot)
    sp = protective_distance(options.separation, speed, stop_time, options.sensor, options.rate)
    base = part.segments[0].behavior.distances
    reactions = [distances_of(values, base, grid).reaction for values in points]
    extra = {
        index: {"t": round(t, 6), **margin_columns(t, sp)} for index, t in enumerate(reactions)
    }
    scenario = Scenario(
        plan=str(plan_path.resolve()),
        segments=tuple(options.segments),
        trace=str(options.human.resolve()) if options.human is not None else None,
        obstruction=options.obstruction,
        sensor=options.sensor,
        rate=options.rate,
        confirm_after=options.confirm_after,
        planning_budget=options.planning_budget,
        planning_latency=options.planning_latency,
        prediction=options.prediction,
    )
    prepare(scenario)  # a bad trace or obstruction is refused here, not in a worker
    columns = ["point", "repeat", "seed", *grid.names, *OUTCOME_COLUMNS]
    record = manifest.build(scenario, grid, options.repeats, options.seed, columns)
    if options.resume:
        manifest.check(out, record)
    expected = {
        (index, repeat): Expected(job_seed(options.seed, index, repeat), values)
        for index, values in enumerate(points)
        for repeat in range(options.repeats)
    }
    out.mkdir(parents=True, exist_ok=True)
    if not options.resume:  # a fresh sweep: no summary or plot of an earlier one stays beside it
        for name in ("summary.csv", "execution_time.png", "execution_time.svg"):
            (out / name).unlink(missing_ok=True)
    results = ResultsFile(out / "results.csv", columns, expected, options.resume)
    written = manifest.write(out, record)
    jobs = [
        Job(scenario, index, values, repeat, expected[(index, repeat)].seed)
        for index, values in enumerate(points)
        for repeat in range(options.repeats)
        if (index, repeat) not in results.done
    ]
    skipped = len(expected) - len(jobs)
    count = [0]

    def row_done(row: dict[str, Any]) -> None:
        results.append(row)
        count[0] += 1
        if on_row is not None:
            on_row(row, count[0], len(jobs))

    def finish() -> tuple[list[dict[str, Any]], list[Path]]:
        """Results in order, summary and plot of every row finished so far."""
        results.close()
        title = f"{plan.task.name}: {', '.join(options.segments)}"
        request = FinishRequest(results.records(), grid.names, options.seed, extra, out, title)
        summary, outputs = finisher.finish(request)
        return summary, [out / "results.csv", outputs[0], written, *outputs[1:]]

    try:
        (executor or InProcess()).run(jobs, row_done)
    except KeyboardInterrupt:
        finish()
        raise
    summary, files = finish()
    return SweepResult(summary, files, count[0], skipped, sp)


def _check_horizon(part: Any, grid: Grid, prediction: PredictionOverride | None) -> None:
    """A swept horizon needs a predictor, and replaces ``--horizon``."""
    axis = grid.axis("horizon")
    if axis is None:
        return
    where = (axis.position, 1 if axis.position else 0)
    if prediction is not None and prediction.horizon is not None:
        message = "--grid horizon sweeps the horizon: give it or --horizon, not both"
        raise UserError(message, [Diagnostic("--grid", *where, "sweep-grid", message)])
    if prediction is not None and prediction.predictor is not None:
        if prediction.predictor != "none":
            return
    elif any(s.behavior.predictor != "none" for s in part.segments):
        return
    message = "--grid horizon: no swept segment predicts (predictor none), so it changes nothing"
    hint = "give a predictor: --predict constant_velocity or --predict kalman"
    raise UserError(message, [Diagnostic("--grid", *where, "sweep-grid", message, hint)])


def _check_costs(part: Any, grid: Grid) -> None:
    used = {c for s in part.segments for c in s.behavior.controllers}
    for axis in grid.axes:
        if not axis.name.startswith("costs."):
            continue
        controller = axis.name.split(".")[1]
        if controller in used:
            continue
        message = f"--grid {axis.name}: no swept segment's behaviour uses controller {controller!r}"
        raise UserError(
            message,
            [
                Diagnostic(
                    "--grid",
                    axis.position,
                    1 if axis.position else 0,
                    "sweep-grid",
                    message,
                    "controllers here: " + ", ".join(sorted(used)),
                )
            ],
        )
