"""``paci send-edo PLAN|RUN_DIR --host H``: open-loop commands to a physical e.DO."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from paci_cli.cli.boundary import boundary


@boundary
def send_edo(
    source: Annotated[
        Path | None,
        typer.Argument(
            help="A plan, or a run directory (with --plan); optional with --init.",
            show_default=False,
        ),
    ] = None,
    host: Annotated[str | None, typer.Option(help="The robot's address (rosbridge).")] = None,
    port: Annotated[int, typer.Option(help="rosbridge port.")] = 9090,
    plan: Annotated[Path | None, typer.Option(help="The plan of a run directory.")] = None,
    speed: Annotated[
        int, typer.Option(help="The plan's timing [%] (per-move overrides).", min=1, max=100)
    ] = 100,
    segments: Annotated[str | None, typer.Option(help="A..B: ids or 1-based indices.")] = None,
    resolution: Annotated[
        int, typer.Option(help="Joint waypoints per motion at least.", min=1, max=100)
    ] = 5,
    record: Annotated[
        Path | None, typer.Option(help="Write every frame sent and received (JSON lines).")
    ] = None,
    dry_run: Annotated[bool, typer.Option(help="Connect to nothing; write the record.")] = False,
    yes: Annotated[
        bool, typer.Option("--yes", help="Do not ask before the robot moves or calibrates.")
    ] = False,
    init: Annotated[
        bool,
        typer.Option(help="Initialise, release the brakes and calibrate (then stream SOURCE)."),
    ] = False,
    heartbeat: Annotated[
        bool, typer.Option(help="Arm the robot's watchdog: it brakes if paci dies.")
    ] = False,
    allow_stale: Annotated[
        bool, typer.Option("--allow-stale", help="Use the plan even if its task file changed.")
    ] = False,
) -> None:
    """Stream a plan (or what a run did) to a Comau e.DO, every command acknowledged."""
    from paci_cli.api import init_edo, send_to_edo
    from paci_cli.edo.protocol import EdoError

    if not dry_run and host is None:
        raise EdoError("give --host (or --dry-run)")
    if source is None and not init:
        raise EdoError("give a plan or a run directory (or --init)")

    def prompt(text: str) -> str:
        try:
            return input(text)
        except EOFError:
            raise EdoError(
                "the operator's answer is needed but stdin is closed",
                "run it in a terminal, or pass --yes (prompts) / a run directory (waits)",
            ) from None

    if init:

        def notches(message: str) -> None:
            if dry_run or yes:
                return
            if prompt(f"{message}. Type 'yes' to calibrate: ").strip().lower() != "yes":
                raise EdoError("calibration not confirmed; nothing calibrated")

        steps = init_edo(
            host,
            port,
            record if source is None else None,
            dry_run,
            before_calibrating=notches,
            on_step=lambda name: print(f"e.DO: {name}"),
        )
        print("the e.DO is calibrated" + (" (already)" if not steps else ""))
    if source is None:
        return
    from paci_cli.plan.io import check_plan_file_fresh

    if plan is not None or not source.is_dir():
        check_plan_file_fresh(plan if plan is not None else source, allow_stale)

    def ask(count: int) -> None:
        if dry_run or yes:
            return
        answer = prompt(
            f"{count} steps will move the e.DO at {host} ({speed} % of the plan's speed). "
            "Type 'yes': "
        )
        if answer.strip().lower() != "yes":
            raise typer.Exit(1)

    def enter(message: str) -> None:
        if dry_run:
            return
        prompt(f"[wait] {message} — press ENTER when done ")

    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

    console = Console(stderr=True)
    with Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        console=console,
        transient=True,
        disable=not console.is_terminal,
    ) as view:
        bar = view.add_task("e.DO", total=None)

        def progress(done: int, total: int, step: object) -> None:
            segment = getattr(step, "segment", "")
            kind = getattr(step, "kind", "")
            view.update(
                bar, completed=done, total=total, description=f"{segment}: {kind} acknowledged"
            )

        sent = send_to_edo(
            source,
            host,
            port,
            plan,
            speed,
            segments,
            resolution,
            record,
            dry_run,
            confirm=enter,
            before_moving=ask,
            heartbeat=heartbeat,
            on_step=progress,
        )
    print(f"{sent} steps sent" + (" (dry run)" if dry_run else ""))
