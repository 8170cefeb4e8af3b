"""``paci sweep PLAN --segment ID --grid ... --out DIR``: parameter studies."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from paci_cli.cli.boundary import boundary


def _obstruction(text: str, segment: str) -> object:
    from paci_cli.errors import Diagnostic, UserError
    from paci_cli.human.synth import Obstruction

    values: dict[str, float] = {}
    for item in text.split(","):
        key, sep, value = item.partition("=")
        try:
            if not sep or key.strip() not in ("at", "start", "duration", "approach"):
                raise ValueError
            values[key.strip()] = float(value)
        except ValueError:
            raise UserError(
                f"bad --obstruct {text!r}",
                [
                    Diagnostic(
                        "--obstruct",
                        0,
                        0,
                        "sweep-grid",
                        f"--obstruct {text!r}: expected at=F,start=S,duration=S[,approach=S]",
                    )
                ],
            ) from None
    return Obstruction(segment, **values)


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
        Path | None, typer.Option(help="Human trace (times from the segment's start).")
    ] = None,
    obstruct: Annotated[
        str | None, typer.Option(help="Forearm across the first segment: at=F,start=S,duration=S.")
    ] = None,
    repeats: Annotated[int, typer.Option(help="Executions per grid point.", min=1)] = 20,
    seed: Annotated[int, typer.Option(help="Seed of the sweep.")] = 0,
    resume: Annotated[bool, typer.Option(help="Skip executions already in results.csv.")] = False,
    workers: Annotated[int, typer.Option(help="Local worker processes (0: all cores).", min=0)] = 0,
    scheduler: Annotated[
        str | None, typer.Option(help="Dask scheduler address tcp://HOST:PORT.")
    ] = None,
    dask_local: Annotated[
        int | None, typer.Option(help="Start a Dask LocalCluster of N workers.", min=1)
    ] = None,
    sensor_rate: Annotated[float, typer.Option(help="Sensor rate [Hz].", min=0.1)] = 5.0,
    sensor_noise: Annotated[float, typer.Option(help="Sensor noise ± [m].", min=0)] = 0.01,
    confirm_after: Annotated[
        float, typer.Option(help="Emulated operator at waits [s].", min=0)
    ] = 2.0,
    human_speed: Annotated[
        float, typer.Option(help="S_p: human approach speed [m/s].", min=0)
    ] = 1.6,
    intrusion: Annotated[float, typer.Option(help="S_p: intrusion distance C [m].", min=0)] = 0.0,
    allow_stale: Annotated[
        bool, typer.Option("--allow-stale", help="Use the plan even if its task file changed.")
    ] = False,
) -> None:
    """Run the chosen segments over a grid of parameters; write results, summary and plot."""
    import os

    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeRemainingColumn,
    )

    from paci_cli.api import run_sweep
    from paci_cli.plan.io import check_plan_file_fresh
    from paci_cli.sweep.executors import DaskCluster, InProcess, ProcessPool
    from paci_cli.sweep.separation import SeparationParameters

    check_plan_file_fresh(plan, allow_stale)

    if scheduler is not None or dask_local is not None:
        executor: object = (
            DaskCluster(scheduler, dask_local) if scheduler is None or dask_local is None else None
        )
        if executor is None:
            raise typer.BadParameter("give --scheduler or --dask-local, not both")
    else:
        count = workers or (os.cpu_count() or 1)
        executor = ProcessPool(count) if count > 1 else InProcess()
    obstruction = _obstruction(obstruct, segment[0]) if obstruct is not None else None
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
        import time

        began = time.perf_counter()

        def advance(row: dict[str, object], done: int, total: int) -> None:
            elapsed = max(time.perf_counter() - began, 1e-9)
            progress.update(bar, completed=done, total=total, rate=done / elapsed)

        result = run_sweep(
            plan,
            segment,
            grid or [],
            out,
            repeats=repeats,
            seed=seed,
            human=human,
            obstruction=obstruction,
            resume=resume,
            executor=executor,
            sensor_rate=sensor_rate,
            sensor_noise=sensor_noise,
            confirm_after=confirm_after,
            separation=SeparationParameters(human_speed=human_speed, intrusion=intrusion),
            on_row=advance,
        )
    from paci_cli.cli.render import print_sweep_table

    print_sweep_table(result.summary)
    sp = result.separation
    print(
        f"{out}: {result.executed} executions run, {result.skipped} resumed; "
        f"S_p = {sp['s_p']:.3f} m (human {sp['human']:.3f}, "
        f"robot {sp['robot_reaction'] + sp['robot_stopping']:.3f}, "
        f"uncertainty {sp['sensor'] + sp['robot_position']:.3f})"
    )
