"""``paci trace``: synthesise a trace for a plan, import a recording, summarise a source.

``paci trace PLAN -o TRACE.csv`` (also ``paci trace synth``) writes a synthetic trace;
``paci trace import BAG -o TRACE.csv --map MAP.yaml`` converts a recording into paci's CSV;
``paci trace show SOURCE [--map MAP.yaml]`` summarises any source (people, parts, rate, gaps).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer
from typer.core import TyperGroup

from paci_cli.cli.boundary import boundary


class _DefaultSynth(TyperGroup):
    """``paci trace PLAN ...`` stays ``paci trace synth PLAN ...`` (the command before groups)."""

    def parse_args(self, ctx: Any, args: list[str]) -> list[str]:
        if args and args[0] not in self.commands and args[0] not in ("--help", "-h"):
            args = ["synth", *args]
        return list(super().parse_args(ctx, args))


app = typer.Typer(
    cls=_DefaultSynth,
    help="Human traces: synthesise one for a plan (the default), import a recording, show one.",
    no_args_is_help=True,
)

MapOption = Annotated[
    Path | None,
    typer.Option(
        "--map", help="Sensing map of a tracker recording (docs/sensing.md).", show_default=False
    ),
]


@app.command(name="import")
@boundary
def import_(
    source: Annotated[
        str, typer.Argument(help="A bag (.bag, .db3, .mcap, a ROS 2 bag folder) or a trace.")
    ],
    out: Annotated[Path, typer.Option("--out", "-o", help="Trace file to write (CSV).")],
    map_path: MapOption = None,
) -> None:
    """Convert a recording into paci's trace (capsules in the robot base frame, per person)."""
    from paci_cli.api import import_trace

    summary = import_trace(source, map_path, out)
    print(f"wrote {out}: {summary.rows} rows, {len(summary.people)} people, {summary.parts} parts")


@app.command()
@boundary
def show(
    source: Annotated[str, typer.Argument(help="A trace, a bag, or rosbridge://HOST:PORT/TOPIC.")],
    map_path: MapOption = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")] = False,
) -> None:
    """Summarise a human source: people, parts, rate, gaps (a live source: a few seconds)."""
    from paci_cli.api import show_trace

    summary = show_trace(source, map_path)
    if as_json:
        import json

        print(json.dumps(summary.to_json(), indent=2))
        return
    for line in summary.lines():
        print(line)


@app.command(name="synth")
@boundary
def trace(
    plan: Annotated[Path, typer.Argument(help="A compiled plan.", show_default=False)],
    out: Annotated[Path, typer.Option("--out", "-o", help="Trace file to write (CSV).")],
    segment: Annotated[
        str | None, typer.Option(help="Segment whose path the forearm obstructs.")
    ] = None,
    at: Annotated[float, typer.Option(help="Where along that path (0..1).", min=0, max=1)] = 0.5,
    start: Annotated[
        float, typer.Option(help="Arrival after the segment's nominal start [s].")
    ] = 0.5,
    duration: Annotated[float, typer.Option(help="How long the forearm stays [s].", min=0)] = 3.0,
    approach: Annotated[
        float, typer.Option(help="Reach-in and withdraw time [s].", min=0.01)
    ] = 0.5,
    speed: Annotated[
        float | None,
        typer.Option(
            help="Approach the path in a straight line at this speed [m/s] (ISO/TS 15066 "
            "hand: 1.6); without it the forearm blends in over --approach.",
            min=0.001,
        ),
    ] = None,
    distance: Annotated[
        float,
        typer.Option(help="With --speed: the approach starts this far from the path [m].", min=0),
    ] = 0.4,
    confirm_after: Annotated[
        float, typer.Option(help="Operator confirms this long after a wait starts [s].", min=0)
    ] = 2.0,
    rate: Annotated[float, typer.Option(help="Rows per second per part [Hz].", min=0.5)] = 10.0,
    jitter: Annotated[
        float, typer.Option(help="Uniform jitter ± on the forearm [m].", min=0)
    ] = 0.0,
    seed: Annotated[int, typer.Option(help="Seed of the jitter.")] = 0,
) -> None:
    """Write a trace: static torso, a forearm (optionally across a segment), confirms.

    With --speed the forearm approaches the path in a straight line from --distance at that
    speed, arriving --start s after the segment's nominal start (docs/trace-format.md).
    """
    from paci_cli.api import synthesize_trace
    from paci_cli.errors import Diagnostic, UserError
    from paci_cli.human.synth import Obstruction

    obstruction = None
    if segment is not None:
        try:
            obstruction = Obstruction(
                segment,
                at=at,
                start=start,
                duration=duration,
                approach=approach,
                speed=speed,
                distance=distance,
            )
        except ValueError as exc:
            raise UserError(
                str(exc), [Diagnostic("--segment", 0, 0, "run-option", str(exc))]
            ) from None
    elif speed is not None:
        message = "--speed needs --segment (the segment whose path the forearm approaches)"
        raise UserError(message, [Diagnostic("--speed", 0, 0, "run-option", message)])
    rows = synthesize_trace(
        plan, out, obstruction, confirm_after=confirm_after, rate=rate, jitter=jitter, seed=seed
    )
    print(f"wrote {out}: {rows} rows")
