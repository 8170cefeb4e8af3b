"""Options several commands share, declared once: online planning, prediction of the human."""

from __future__ import annotations

from typing import Annotated

import typer

PlanningBudget = Annotated[
    int | None,
    typer.Option(
        help="Validity checks per online replan/reconnect attempt (default: the plan's).", min=1
    ),
]

PlanningLatency = Annotated[
    str,
    typer.Option(
        help="Simulated duration of an online planning attempt: 'model' (from its work), "
        "or seconds (0: instantaneous)."
    ),
]


def planning_latency(text: str) -> float | None:
    """``--planning-latency``: ``model`` (None) or seconds, a located error when neither."""
    from paci_cli.errors import Diagnostic, UserError
    from paci_cli.run.latency import parse_latency

    try:
        return parse_latency(text)
    except ValueError:
        message = f"--planning-latency {text!r}: expected 'model' or seconds >= 0"
        raise UserError(
            message, [Diagnostic("--planning-latency", 0, 0, "run-option", message)]
        ) from None


Predict = Annotated[
    str | None,
    typer.Option(
        "--predict",
        help="Predictor of the human's motion for every segment: none, constant_velocity, "
        "kalman (default: each segment's own, from the task).",
        metavar="MODEL",
        show_default=False,
    ),
]

Horizon = Annotated[
    float | None,
    typer.Option(
        "--horizon",
        help="Decide on the minimum separation predicted this far ahead [s] for every "
        "segment (0: as sensed; default: each segment's own).",
        show_default=False,
    ),
]

# the executors and the emulated cell that `paci sweep` and `paci tune` share
Workers = Annotated[int, typer.Option(help="Local worker processes (0: all cores).", min=0)]
Scheduler = Annotated[str | None, typer.Option(help="Dask scheduler address tcp://HOST:PORT.")]
DaskLocal = Annotated[
    int | None, typer.Option(help="Start a Dask LocalCluster of N workers.", min=1)
]
ControlRate = Annotated[float, typer.Option(help="Control rate [Hz].", min=1, max=10000)]
SensorRate = Annotated[float, typer.Option(help="Sensor rate [Hz].", min=0.1)]
SensorNoise = Annotated[float, typer.Option(help="Uniform noise ± [m].", min=0)]
SensorLatency = Annotated[float, typer.Option(help="Sensor latency [s].", min=0)]
StaleAfter = Annotated[
    float | None, typer.Option(help="A part not refreshed this long [s] is a fault.", min=0.01)
]
ConfirmAfter = Annotated[float, typer.Option(help="Emulated operator at waits [s].", min=0)]
HumanSpeed = Annotated[float, typer.Option(help="S_p: human approach speed [m/s].", min=0)]
Intrusion = Annotated[float, typer.Option(help="S_p: intrusion distance C [m].", min=0)]
