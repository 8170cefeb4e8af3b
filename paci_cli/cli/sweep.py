"""``paci sweep PLAN --segment ID --grid ... --out DIR``: parameter studies."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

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
    from paci_cli.human.synth import Obstruction

OBSTRUCT_KEYS = ("at", "start", "duration", "approach", "speed", "distance")


def _obstruction(text: str, segment: str) -> Obstruction:
    """``at=F,start=S,duration=S[,approach=S][,speed=M/S,distance=M]`` as an obstruction."""
    from paci_cli.errors import Diagnostic, UserError
    from paci_cli.human.synth import Obstruction

    def refuse(message: str, col: int) -> UserError:
        return UserError(
            message,
            [
                Diagnostic(
                    "--obstruct",
                    1,
                    col,
                    "sweep-grid",
                    f"--obstruct {text!r}: {message}",
                    "expected at=F,start=S,duration=S[,approach=S][,speed=M/S,distance=M]",
                )
            ],
        )

    values: dict[str, float] = {}
    col = 1
    for item in text.split(","):
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep or key not in OBSTRUCT_KEYS:
            raise refuse(f"unknown setting {key!r}" if sep else f"{item!r} is not KEY=VALUE", col)
        if key in values:
            raise refuse(f"{key} is given twice", col)
        try:
            values[key] = float(value)
        except ValueError:
            raise refuse(f"{key}={value!r} is not a number", col + len(item) - len(value)) from None
        col += len(item) + 1
    try:
        return Obstruction(segment, **values)
    except ValueError as exc:
        raise refuse(str(exc), 1) from None


def _recorded_trace(human: str, human_map: Path | None, out: Path) -> Path:
    """The trace file a sweep's executions read: a bag is converted to OUT/human.csv once."""
    from paci_cli.api import import_trace
    from paci_cli.errors import Diagnostic, UserError
    from paci_cli.human.sources import SOURCES, source_kind

    kind = source_kind(human)
    if kind == "csv" and human_map is None:
        return Path(human)
    if SOURCES.get(kind).live:
        message = f"a sweep repeats executions and cannot use a live source ({human})"
        hint = "record it with paci run (RUN/received.csv) and sweep over that"
        raise UserError(message, [Diagnostic("--human", 0, 0, "source", message, hint)])
    out.mkdir(parents=True, exist_ok=True)
    target = out / "human.csv"
    import_trace(human, human_map, target)
    return target


@boundary
def sweep(
    plan: Annotated[Path, typer.Argument(help="A compiled plan.", show_default=False)],
    segment: Annotated[list[str], typer.Option("--segment", help="Segment(s) to execute.")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Folder for results, summary, plot.")],
    grid: Annotated[
        list[str] | None,
        typer.Option("--grid", help="NAME=START:STOP:N or NAME=V1,V2 (d, R, t, costs.X.Y)."),
    ] = None,
    human: Annotated[
        str | None,
        typer.Option(
            help="Human trace (times from the segment's start), or a bag with --map "
            "(converted to OUT/human.csv first)."
        ),
    ] = None,
    human_map: Annotated[
        Path | None,
        typer.Option("--map", help="Sensing map of a bag (docs/sensing.md).", show_default=False),
    ] = None,
    obstruct: Annotated[
        str | None,
        typer.Option(
            help="Forearm across the first segment: at=F,start=S,duration=S and optionally "
            "approach=S, speed=M/S, distance=M (with speed: a straight approach from that "
            "distance), comma-separated."
        ),
    ] = None,
    repeats: Annotated[int, typer.Option(help="Executions per grid point.", min=1)] = 20,
    seed: Annotated[int, typer.Option(help="Seed of the sweep.")] = 0,
    resume: Annotated[
        bool, typer.Option(help="Keep the executions already in DIR (of this same sweep).")
    ] = False,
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
    allow_stale: Annotated[
        bool, typer.Option("--allow-stale", help="Use the plan even if its task file changed.")
    ] = False,
) -> None:
    """Run the chosen segments over a grid of parameters; write results, summary and plot."""
    import os
    import time

    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeRemainingColumn,
    )

    from paci_cli.api import run_sweep
    from paci_cli.errors import Diagnostic, UserError
    from paci_cli.human.prediction.separation import override_of
    from paci_cli.human.sensor import sensor_options
    from paci_cli.plan.io import check_plan_file_fresh
    from paci_cli.sweep.executors import DaskCluster, Executor, InProcess, ProcessPool
    from paci_cli.sweep.separation import SeparationParameters
    from paci_cli.sweep.study import SweepOptions

    check_plan_file_fresh(plan, allow_stale)
    trace = _recorded_trace(human, human_map, out) if human is not None else None

    latency = parse_planning_latency(planning_latency)
    executor: Executor
    if scheduler is not None and dask_local is not None:
        message = "give --scheduler or --dask-local, not both"
        raise UserError(message, [Diagnostic("--dask-local", 0, 0, "run-option", message)])
    if scheduler is not None or dask_local is not None:
        executor = DaskCluster(scheduler, dask_local)
    else:
        count = workers or (os.cpu_count() or 1)
        executor = ProcessPool(count) if count > 1 else InProcess()
    options = SweepOptions(
        segments=tuple(segment),
        grid=tuple(grid or ()),
        repeats=repeats,
        seed=seed,
        human=trace,
        obstruction=_obstruction(obstruct, segment[0]) if obstruct is not None else None,
        sensor=sensor_options(sensor_rate, sensor_noise, sensor_latency, stale_after, seed),
        rate=rate,
        confirm_after=confirm_after,
        separation=SeparationParameters(human_speed=human_speed, intrusion=intrusion),
        planning_budget=planning_budget,
        planning_latency=latency,
        resume=resume,
        prediction=override_of(predict, horizon),
    )
    console = Console(stderr=True)
    with Progress(
        TextColumn("sweep"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.fields[rate]:.1f} exec/s"),
        TimeRemainingColumn(),
        console=console,
        transient=True,
        disable=not console.is_terminal,
    ) as progress:
        bar = progress.add_task("sweep", total=None, rate=0.0)
        began = time.perf_counter()

        def advance(row: dict[str, object], done: int, total: int) -> None:
            elapsed = max(time.perf_counter() - began, 1e-9)  # display only, never a result
            progress.update(bar, completed=done, total=total, rate=done / elapsed)

        result = run_sweep(plan, out, options, executor, on_row=advance)
    from paci_cli.cli.render import print_sweep_table

    print_sweep_table(result.summary)
    sp = result.separation
    counts = {k: sum(int(r[k]) for r in result.summary) for k in ("completed", "failsafe", "other")}
    print(
        f"{out}: {result.executed} executions run, {result.skipped} resumed; "
        f"{counts['completed']} completed, {counts['failsafe']} fail-safe, "
        f"{counts['other']} other (statistics over completed executions only)\n"
        f"S_p = {sp.total:.3f} m = human {sp.human:.3f} (v_h {sp.human_speed:g} m/s × "
        f"(T_r {sp.reaction_time:.3f} + T_s {sp.stopping_time:.3f} s)) + robot "
        f"{sp.robot_reaction + sp.robot_stopping:.3f} (v_r {sp.robot_speed:.3f} m/s) + "
        f"intrusion {sp.intrusion:.3f} + uncertainty {sp.sensor + sp.robot_position:.3f}; "
        "summary.csv gives t - S_p per point"
    )
