"""``paci hov build|show``: human occupancy volumes from traces."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from paci_cli.cli.boundary import boundary

app = typer.Typer(
    help="Human occupancy volumes (Pellegrinelli 2016): build, show and check them.",
    no_args_is_help=True,
)


@app.command()
@boundary
def build(
    traces: Annotated[
        list[Path], typer.Argument(help="Recorded traces.", show_default=False, metavar="TRACE")
    ],
    out: Annotated[Path, typer.Option("--out", "-o", help="Occupancy file to write (YAML).")],
    voxel: Annotated[float, typer.Option(help="Voxel edge [m].", min=0.005, max=0.5)] = 0.04,
    thresholds: Annotated[
        str, typer.Option(help="Probability thresholds of the HOVs.")
    ] = "0.1,0.3,0.6",
    rate: Annotated[float, typer.Option(help="Sampling of the traces [Hz].", min=0.5)] = 10.0,
    exclude: Annotated[list[str] | None, typer.Option(help="Body parts to leave out.")] = None,
    window: Annotated[
        str | None, typer.Option(help="START:END [s]: only this time window of the traces.")
    ] = None,
) -> None:
    """Build the voxel grid: per voxel, the fraction of time the operator occupies it."""
    from paci_cli.errors import Diagnostic, UserError
    from paci_cli.human.occupancy_build import build_grid, write_grid
    from paci_cli.human.trace import load_trace

    try:
        levels = [float(v) for v in thresholds.split(",")]
        if not all(0.0 <= v <= 1.0 for v in levels):
            raise ValueError
    except ValueError:
        raise UserError(
            "bad thresholds",
            [
                Diagnostic(
                    "--thresholds",
                    0,
                    0,
                    "value",
                    "--thresholds: probabilities in [0, 1], comma-separated",
                )
            ],
        ) from None
    span = None
    if window is not None:
        try:
            start_s, end_s = window.split(":")
            span = (float(start_s), float(end_s))
            if not span[0] < span[1]:
                raise ValueError
        except ValueError:
            raise UserError(
                "bad window",
                [
                    Diagnostic(
                        "--window", 0, 0, "value", "--window: START:END in seconds, START < END"
                    )
                ],
            ) from None
    loaded = [load_trace(t, str(t)) for t in traces]
    grid = build_grid(loaded, voxel, levels, rate, tuple(exclude or ()), span)
    write_grid(out, grid)
    print(f"wrote {out}: {len(grid['voxels'])} occupied voxels from {len(loaded)} trace(s)")  # type: ignore[arg-type]


@app.command()
@boundary
def show(
    volumes: Annotated[Path, typer.Argument(help="An occupancy file.", show_default=False)],
) -> None:
    """Summarise an occupancy file: cells per HOV, occupied volume, extent."""
    from paci_cli.human.occupancy import load_volumes

    occupancy = load_volumes(volumes, str(volumes))
    print(f"{volumes}: {occupancy.count} occupied cells")
    if occupancy.count:
        lo, hi = occupancy.lows.min(axis=0), occupancy.highs.max(axis=0)
        print(
            f"  extent [m]: x {lo[0]:.2f}..{hi[0]:.2f}, y {lo[1]:.2f}..{hi[1]:.2f}, "
            f"z {lo[2]:.2f}..{hi[2]:.2f}"
        )
    for threshold in occupancy.thresholds:
        cells = occupancy.above(threshold)
        volume = (
            float(((occupancy.highs - occupancy.lows)[cells].prod(axis=1)).sum())
            if len(cells)
            else 0.0
        )
        print(f"  HOV p >= {threshold:g}: {len(cells)} cells, {volume * 1000:.1f} l")


@app.command()
@boundary
def check(
    plan: Annotated[Path, typer.Argument(help="A compiled plan.", show_default=False)],
    segment: Annotated[str, typer.Option(help="The human_occupancy_volumes segment.")],
    human: Annotated[list[Path], typer.Option("--human", help="Held-out traces.")],
    confirm_after: Annotated[
        float, typer.Option(help="Emulated operator at waits [s].", min=0)
    ] = 2.0,
) -> None:
    """Predicted vs simulated execution time of every candidate, on held-out traces."""
    from rich.console import Console
    from rich.table import Table

    from paci_cli.api import check_hov

    rows = check_hov(plan, segment, human, confirm_after)
    table = Table(
        title=f"{segment}: predicted (building traces) vs simulated (held-out, {len(human)}) [s]",
        title_justify="left",
    )
    columns = ("candidate", "nominal", "stops p/s", "detours p/s", "predicted", "simulated")
    for column in (*columns, "95 % CI", "error", ""):
        table.add_column(column, justify="right")
    for r in rows:
        if "simulated" not in r:
            table.add_row(r["label"], r["reason"] or "infeasible", *[""] * 7)
            continue
        marks = [w for w, on in (("chosen", r["chosen"]), ("fastest", r["best"])) if on]
        failed = sum(s != "completed" for s in r["statuses"])
        table.add_row(
            r["label"],
            f"{r['nominal']:.2f}",
            f"{r['predicted_stops']:.2f} / {r['simulated_stops']:.2f}",
            f"{r['predicted_detours']:.2f} / {r['simulated_detours']:.2f}",
            f"{r['predicted']:.2f}",
            f"{r['simulated']:.2f}",
            f"{r['simulated_low']:.2f}..{r['simulated_high']:.2f}",
            f"{r['error'] * 100:.1f} %",
            ", ".join(marks + ([f"{failed} run(s) not completed"] if failed else [])),
        )
    Console(markup=False, width=130).print(table)
    print(verdict(rows))


def verdict(rows: list[dict[str, Any]]) -> str:
    """One sentence: was the chosen candidate the fastest, did it beat ignoring the volumes."""
    simulated = [r for r in rows if "simulated" in r]
    chosen = next((r for r in simulated if r["chosen"]), None)
    if chosen is None:
        return "no chosen candidate was simulated"
    ignore = next((r for r in simulated if r["threshold"] is None), None)
    low, high = chosen["error_range"]
    text = (
        f"chosen ({chosen['label']}): "
        + ("the fastest" if chosen["best"] else "not the fastest")
        + f" of {len(simulated)} distinct feasible candidate(s); prediction error "
        f"{chosen['error'] * 100:.1f} % (over the interval: {low * 100:.1f}..{high * 100:.1f} %)"
    )
    if ignore is not None and ignore is not chosen:
        gain = ignore["simulated"] - chosen["simulated"]
        text += f"; {gain:.2f} s faster than ignoring the volumes"
    return text
