"""``paci run PLAN --human TRACE --out DIR``: the online module."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from paci_cli.cli.boundary import boundary
from paci_cli.cli.options import Horizon, PlanningBudget, PlanningLatency, Predict
from paci_cli.cli.options import planning_latency as parse_planning_latency


def _behaviors(values: list[str]) -> dict[str, str]:
    out = {}
    for value in values:
        segment, sep, kind = value.partition("=")
        if not sep or not segment or not kind:
            raise typer.BadParameter(f"expected SEGMENT=BEHAVIOR, got {value!r}")
        out[segment] = kind
    return out


def _backend_options(values: list[str]) -> dict[str, str]:
    out = {}
    for value in values:
        key, sep, text = value.partition("=")
        if not sep or not key:
            raise typer.BadParameter(f"expected KEY=VALUE, got {value!r}")
        out[key.strip()] = text.strip()
    return out


@boundary
def run(
    plan: Annotated[Path, typer.Argument(help="A compiled plan.", show_default=False)],
    out: Annotated[Path, typer.Option("--out", "-o", help="Run directory to write.")],
    human: Annotated[
        str | None,
        typer.Option(
            "--human",
            help="Human source: a trace (CSV), a bag (.bag, .db3, .mcap) or "
            "rosbridge://HOST:PORT/TOPIC (live); without it the cell is empty.",
            show_default=False,
        ),
    ] = None,
    human_map: Annotated[
        Path | None,
        typer.Option(
            "--map",
            help="Sensing map of a bag or live source: tracker joints to body parts "
            "(docs/sensing.md).",
            show_default=False,
        ),
    ] = None,
    rate: Annotated[float, typer.Option(help="Control rate [Hz].", min=1, max=10000)] = 100.0,
    sensor_rate: Annotated[float, typer.Option(help="Sensor rate [Hz].", min=0.1)] = 5.0,
    sensor_noise: Annotated[float, typer.Option(help="Uniform noise ± [m].", min=0)] = 0.01,
    sensor_latency: Annotated[float, typer.Option(help="Sensor latency [s].", min=0)] = 0.0,
    stale_after: Annotated[
        float | None,
        typer.Option(
            help="A part not refreshed this long [s] is a fault (a live source: also silence "
            "or message age; 0.5 s without it).",
            min=0.01,
        ),
    ] = None,
    seed: Annotated[int, typer.Option(help="Seed of the sensor noise and online planners.")] = 0,
    planning_budget: PlanningBudget = None,
    planning_latency: PlanningLatency = "model",
    predict: Predict = None,
    horizon: Horizon = None,
    backend: Annotated[
        str, typer.Option(help="Robot backend (paci kinds lists them with their options).")
    ] = "sim",
    host: Annotated[
        str | None, typer.Option(help="The robot's address (backends that connect, e.g. edo).")
    ] = None,
    port: Annotated[int | None, typer.Option(help="The robot's port (edo: rosbridge).")] = None,
    backend_option: Annotated[
        list[str] | None,
        typer.Option("--backend-option", "-B", help="KEY=VALUE: a backend option (repeatable)."),
    ] = None,
    behavior: Annotated[
        list[str] | None,
        typer.Option(
            "--behavior",
            help="Run a segment with another behaviour (repeatable).",
            metavar="SEGMENT=BEHAVIOR",
        ),
    ] = None,
    max_time: Annotated[
        float | None, typer.Option(help="End the run after this simulated time [s].", min=0.1)
    ] = None,
    interactive: Annotated[
        bool, typer.Option(help="Waits without a confirm in the trace wait for ENTER.")
    ] = False,
    confirm_after: Annotated[
        float | None,
        typer.Option(
            help="Emulated operator: confirm each wait this long after it starts [s].", min=0
        ),
    ] = None,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No table.")] = False,
    allow_stale: Annotated[
        bool, typer.Option("--allow-stale", help="Use the plan even if its task file changed.")
    ] = False,
) -> None:
    """Execute a plan against a human trace (or an empty cell); write the run directory."""
    from paci_cli.api import run_plan_files
    from paci_cli.cli.render_run import print_run_table
    from paci_cli.human.prediction.separation import override_of
    from paci_cli.human.sensor import sensor_options
    from paci_cli.plan.io import check_plan_file_fresh
    from paci_cli.run.loop import RunOptions
    from paci_cli.run.replanning import OnlinePlanning

    check_plan_file_fresh(plan, allow_stale)
    settings = _backend_options(backend_option or [])
    if host is not None:
        settings["host"] = host
    if port is not None:
        settings["port"] = str(port)

    def enter(message: str) -> None:
        input(f"[wait] {message} — press ENTER to continue ")

    options = RunOptions(
        rate=rate,
        seed=seed,
        max_time=max_time,
        behaviors=_behaviors(behavior or []),
        wait_for_enter=enter if interactive else None,
        confirm_after=confirm_after,
        online_planning=OnlinePlanning(latency=parse_planning_latency(planning_latency)),
        planning_budget=planning_budget,
        prediction=override_of(predict, horizon),
    )
    sensor = sensor_options(sensor_rate, sensor_noise, sensor_latency, stale_after, seed)
    from rich.console import Console

    console = Console(stderr=True)
    if quiet or not console.is_terminal:
        result = run_plan_files(
            plan, human, out, options, sensor, None, backend, settings, human_map
        )
    else:
        from paci_cli.cli.render_run import LiveRunView

        with LiveRunView(console) as view:
            result = run_plan_files(
                plan, human, out, options, sensor, view.update, backend, settings, human_map
            )
    if not quiet:
        print_run_table(result.summary)
        print(
            f"{out}: {result.status}"
            + (f" ({result.summary.reason})" if result.summary.reason else "")
        )
    raise typer.Exit(result.exit_code)
