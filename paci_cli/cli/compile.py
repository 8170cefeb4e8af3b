"""``paci compile TASK -o PLAN``: the offline module."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from paci_cli.cli.boundary import boundary


def default_plan_path(task: Path) -> Path:
    """Where a task's plan goes by default: beside it, ``cell.yaml`` → ``cell.plan.json``.

    A ``.task`` before the extension goes too (``cell.task.yaml`` → ``cell.plan.json``).
    """
    stem = task.name
    for suffix in (".yaml", ".yml"):
        stem = stem.removesuffix(suffix)
    stem = stem.removesuffix(".task") or stem
    return task.with_name(f"{stem}.plan.json")


@boundary
def compile(
    task: Annotated[Path, typer.Argument(help="The task file.", show_default=False)],
    out: Annotated[
        Path | None,
        typer.Option(
            "--out",
            "-o",
            help="Where to write the plan (JSON); by default beside the task: TASK.plan.json.",
            show_default=False,
        ),
    ] = None,
    seed: Annotated[
        int, typer.Option(help="Seed of the planners (same seed, same plan).", min=0)
    ] = 1,
    step: Annotated[
        float, typer.Option(help="Trajectory sample step [s].", min=0.0001, max=0.1)
    ] = 0.01,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No progress, no table.")] = False,
) -> None:
    """Plan every segment, insert connections, time-parameterise, write the plan."""
    from paci_cli.api import compile_task

    if out is None:
        out = default_plan_path(task)
    if quiet:  # nothing to display: rich is not even imported (a cold start pays for it)
        compile_task(task, out, seed=seed, step=step, display=str(task))
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

    from paci_cli.cli.render import print_plan_table

    console = Console(stderr=True)
    if not console.is_terminal:
        plan = compile_task(task, out, seed=seed, step=step, display=str(task))
    else:
        with Progress(
            TextColumn("compiling {task.description}"),
            BarColumn(),
            MofNCompleteColumn(),
            console=console,
            transient=True,
        ) as progress:
            bar = progress.add_task(str(task), total=None)

            def advance(done: int, total: int, segment: str) -> None:
                progress.update(bar, completed=done, total=total, description=segment)

            plan = compile_task(
                task, out, seed=seed, step=step, display=str(task), progress=advance
            )
    print_plan_table(plan)
    total = plan.timings["total_s"] * 1000
    print(f"wrote {out}: {len(plan.segments)} segments, compiled in {total:.0f} ms")
