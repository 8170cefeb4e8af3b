"""``paci tune PLAN ...``, ``paci tune show STUDY``, ``paci tune apply STUDY``: tuning studies."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from typer.core import TyperGroup

from paci_cli.cli.boundary import boundary
from paci_cli.cli.options import (
    ConfirmAfter,
    ControlRate,
    DaskLocal,
    Horizon,
    HumanSpeed,
    Intrusion,
    PlanningBudget,
    PlanningLatency,
    Predict,
    Scheduler,
    SensorLatency,
    SensorNoise,
    SensorRate,
    StaleAfter,
    Workers,
)
from paci_cli.cli.options import planning_latency as parse_planning_latency

if TYPE_CHECKING:
    from paci_cli.sweep.executors import Executor

DEFAULT_STUDY = "sqlite:///tune.db"


class _TuneGroup(TyperGroup):
    """``paci tune PLAN ...`` runs a study; ``show`` and ``apply`` are subcommands."""

    def parse_args(self, ctx: Any, args: list[str]) -> list[str]:
        if args and args[0] not in self.commands and args[0] not in ("--help", "-h"):
            args = ["run", *args]
        return super().parse_args(ctx, args)


app = typer.Typer(
    cls=_TuneGroup,
    help="Tuning studies: the parameters that maximise safety and productivity together "
    "(PLAN: run or continue a study; show; apply).",
    no_args_is_help=True,
)


def executor_of(workers: int, scheduler: str | None, dask_local: int | None) -> Executor:
    """The executor of ``--workers``, ``--scheduler`` and ``--dask-local`` (as ``paci sweep``)."""
    import os

    from paci_cli.errors import Diagnostic, UserError
    from paci_cli.sweep.executors import DaskCluster, InProcess, ProcessPool

    if scheduler is not None and dask_local is not None:
        message = "give --scheduler or --dask-local, not both"
        raise UserError(message, [Diagnostic("--dask-local", 0, 0, "run-option", message)])
    if scheduler is not None or dask_local is not None:
        return DaskCluster(scheduler, dask_local)
    count = workers or (os.cpu_count() or 1)
    return ProcessPool(count) if count > 1 else InProcess()


@app.command("run", help="Run or continue a study (also: paci tune PLAN ...).")
@boundary
def run(
    plan: Annotated[Path, typer.Argument(help="A compiled plan.", show_default=False)],
    segment: Annotated[list[str], typer.Option("--segment", help="Segment(s) to execute.")],
    space: Annotated[
        list[str],
        typer.Option(help="NAME=LOW:HIGH[:log] or NAME=V1,V2 (d, R, t, horizon, CONTROLLER.TERM)."),
    ],
    objective: Annotated[
        list[str] | None,
        typer.Option(
            help="time, time_p95, min_separation, failsafe_rate, margin, stopped_time "
            "(default: time and min_separation)."
        ),
    ] = None,
    constraint: Annotated[
        list[str] | None, typer.Option(help="no_failsafe, t>=S_p, METRIC<=X or METRIC>=X.")
    ] = None,
    trials: Annotated[int, typer.Option(help="Trials the study should hold.", min=1)] = 50,
    repeats: Annotated[int, typer.Option(help="Executions per trace and trial.", min=1)] = 20,
    batch: Annotated[int, typer.Option(help="Trials asked and run together.", min=1)] = 4,
    seed: Annotated[int, typer.Option(help="Seed of the study.")] = 0,
    sampler: Annotated[str, typer.Option(help="tpe, nsga2 or random.")] = "tpe",
    startup: Annotated[int, typer.Option(help="TPE: random trials first.", min=1)] = 10,
    population: Annotated[int, typer.Option(help="NSGA-II population.", min=2)] = 20,
    study: Annotated[
        str, typer.Option(help="Storage: sqlite:///FILE.db, a SQLAlchemy URL, or a file.")
    ] = DEFAULT_STUDY,
    study_name: Annotated[str, typer.Option(help="The study's name in the storage.")] = "tune",
    human: Annotated[
        list[Path] | None, typer.Option(help="Human trace(s) (times from the segment's start).")
    ] = None,
    obstruct: Annotated[
        str | None,
        typer.Option(help="Forearm across the first segment (as paci sweep --obstruct)."),
    ] = None,
    workers: Workers = 0,
    scheduler: Scheduler = None,
    dask_local: DaskLocal = None,
    rate: ControlRate = 100.0,
    sensor_rate: SensorRate = 5.0,
    sensor_noise: SensorNoise = 0.01,
    sensor_latency: SensorLatency = 0.0,
    stale_after: StaleAfter = None,
    confirm_after: ConfirmAfter = 2.0,
    planning_budget: PlanningBudget = None,
    planning_latency: PlanningLatency = "model",
    predict: Predict = None,
    horizon: Horizon = None,
    human_speed: HumanSpeed = 1.6,
    intrusion: Intrusion = 0.0,
    reclaim: Annotated[
        bool,
        typer.Option(
            "--reclaim", help="Re-run every RUNNING trial, also other hosts' (none is working)."
        ),
    ] = False,
    allow_stale: Annotated[
        bool, typer.Option("--allow-stale", help="Use the plan even if its task file changed.")
    ] = False,
) -> None:
    """Search the space for the trade-offs of the objectives; print the Pareto front.

    Each trial runs the segments for every trace × repeat through the sweep's executions;
    the study lives in --study and continues where it stopped when run again.
    """
    from rich.console import Console

    from paci_cli.api import run_tune, tune_findings
    from paci_cli.cli.sweep import _obstruction
    from paci_cli.human.prediction.separation import override_of
    from paci_cli.human.sensor import sensor_options
    from paci_cli.plan.io import check_plan_file_fresh
    from paci_cli.sweep.separation import SeparationParameters
    from paci_cli.tune.study import TuneOptions

    check_plan_file_fresh(plan, allow_stale)
    options = TuneOptions(
        segments=tuple(segment),
        space=tuple(space),
        objectives=tuple(objective or ("time", "min_separation")),
        constraints=tuple(constraint or ()),
        trials=trials,
        repeats=repeats,
        batch=batch,
        seed=seed,
        sampler=sampler,
        startup=startup,
        population=population,
        storage=study,
        name=study_name,
        humans=tuple(human or ()),
        obstruction=_obstruction(obstruct, segment[0]) if obstruct is not None else None,
        sensor=sensor_options(sensor_rate, sensor_noise, sensor_latency, stale_after, seed),
        rate=rate,
        confirm_after=confirm_after,
        separation=SeparationParameters(human_speed=human_speed, intrusion=intrusion),
        planning_budget=planning_budget,
        planning_latency=parse_planning_latency(planning_latency),
        prediction=override_of(predict, horizon),
        reclaim=reclaim,
    )
    console = Console(stderr=True)

    def progress(number: int, state: str, done: int, wanted: int) -> None:
        if console.is_terminal:
            console.print(f"trial {number}: {state} ({done}/{wanted})", highlight=False)

    result = run_tune(plan, options, executor_of(workers, scheduler, dask_local), progress)
    from paci_cli.cli.render_tune import print_findings

    print_findings(tune_findings(study, study_name), limit=10)
    again = f", {len(result.reclaimed)} interrupted re-run" if result.reclaimed else ""
    print(
        f"{study} [{study_name}]: {result.ran} trials run now{again}; the study holds "
        f"{result.finished} finished trials; S_p = {result.s_p:.3f} m"
    )


@app.command()
@boundary
def show(
    study: Annotated[str, typer.Argument(help="The study's storage (URL or SQLite file).")],
    study_name: Annotated[str, typer.Option(help="The study's name in the storage.")] = "tune",
    every: Annotated[
        bool, typer.Option("--all", help="List every trial, not only the front.")
    ] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
) -> None:
    """Print a study's Pareto front, its best trade-offs and (--all) every trial."""
    from paci_cli.api import tune_findings
    from paci_cli.cli.render_tune import findings_json, print_findings

    found = tune_findings(study, study_name)
    if as_json:
        print(findings_json(found))
        return
    print_findings(found, every=every)


@app.command()
@boundary
def apply(
    study: Annotated[str, typer.Argument(help="The study's storage (URL or SQLite file).")],
    task: Annotated[Path, typer.Argument(help="The tuned task file.", show_default=False)],
    trial: Annotated[int, typer.Option(help="The trial to apply (see paci tune show).")],
    out: Annotated[Path, typer.Option("--as", help="The derived task file to write.")],
    study_name: Annotated[str, typer.Option(help="The study's name in the storage.")] = "tune",
    name: Annotated[str | None, typer.Option(help="The derived task's name.")] = None,
) -> None:
    """Write a task that extends TASK with the trial's parameters (validated)."""
    from paci_cli.api import apply_tune_trial

    print(apply_tune_trial(study, study_name, trial, task, out, name))
