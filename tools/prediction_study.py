"""The paper's horizon question (§7), measured: docs/prediction.md's tables and figures.

Compiles customization A, then sweeps segment 5 (``transfer-A-C``) over the prediction
horizon and the reaction distance t, for two operators: the slow approach of
``make sweep-paper`` (the forearm slides onto the path at 0.2 m/s from 0.3 m and stays 15 s)
and a fast one (1.0 m/s from 0.6 m, 3 s), each with the constant-velocity and the Kalman
predictor; and runs the whole task on the example traces (examples/traces, case 1–3) with and
without prediction. Writes ``docs/prediction/study.csv``, ``docs/prediction/traces.csv`` and
the PNG figures beside them. Every number is a result of the inputs and seeds (no clock): the
same files on any machine. Runs in a few minutes on one core.

    .venv/bin/python tools/prediction_study.py [--out docs/prediction] [--repeats 3]
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import statistics
import tempfile
from pathlib import Path
from typing import Any

from paci_cli.api import compile_task, read_plan, robot_for_plan, run_sweep
from paci_cli.human.prediction.separation import PredictionOverride
from paci_cli.human.sensor import SensorOptions
from paci_cli.human.synth import Obstruction
from paci_cli.human.trace import load_trace
from paci_cli.io import atomic_write_text
from paci_cli.run.loop import RunOptions, simulate
from paci_cli.sweep.executors import InProcess
from paci_cli.sweep.results import read_rows
from paci_cli.sweep.study import SweepOptions

ROOT = Path(__file__).resolve().parent.parent
SEGMENT = "transfer-A-C"
HORIZONS = "horizon=0:1.0:6"
REACTIONS = "t=0.15,0.2,0.25"
PREDICTORS = ("constant_velocity", "kalman")
OPERATORS = {
    "slow (0.2 m/s from 0.3 m, make sweep-paper)": Obstruction(
        SEGMENT, at=0.5, start=1.0, duration=15.0, speed=0.2, distance=0.3
    ),
    "fast (1.0 m/s from 0.6 m)": Obstruction(
        SEGMENT, at=0.5, start=1.0, duration=3.0, speed=1.0, distance=0.6
    ),
}
METRICS = {
    "first_stop_separation": "separation at the first stop [m]",
    "min_separation": "minimum separation [m]",
    "execution_time": "execution time of segment 5 [s]",
}


def _mean(values: list[float]) -> float:
    finite = [v for v in values if math.isfinite(v)]
    return round(statistics.fmean(finite), 4) if finite else math.nan


def sweep(plan: Path, work: Path, repeats: int) -> list[dict[str, Any]]:
    """Mean first-stop separation, minimum separation and time per (operator, predictor, point)."""
    rows: list[dict[str, Any]] = []
    for k, (operator, obstruction) in enumerate(OPERATORS.items()):
        for predictor in PREDICTORS:
            out = work / f"sweep-{k}-{predictor}"
            options = SweepOptions(
                segments=(SEGMENT,),
                grid=(REACTIONS, HORIZONS),
                repeats=repeats,
                seed=0,
                obstruction=obstruction,
                prediction=PredictionOverride(predictor, None),
            )
            run_sweep(plan, out, options, InProcess())
            groups: dict[tuple[float, float], list[dict[str, str]]] = {}
            for row in read_rows(out / "results.csv"):
                groups.setdefault((float(row["t"]), float(row["horizon"])), []).append(dict(row))
            for (t, horizon), runs in sorted(groups.items()):
                done = [r for r in runs if r["status"] == "completed"]
                rows.append(
                    {
                        "operator": operator,
                        "predictor": predictor,
                        "t": t,
                        "horizon": horizon,
                        "completed": len(done),
                        "failsafe": sum(r["status"] == "failsafe" for r in runs),
                        **{m: _mean([float(r[m]) for r in done]) for m in METRICS},
                        "first_stop_time": _mean([float(r["first_stop_time"]) for r in done]),
                        "stops": _mean([float(r["stops"]) for r in done]),
                    }
                )
    return rows


def traces(plan_path: Path) -> list[dict[str, Any]]:
    """The whole task on the example traces, without and with prediction."""
    plan = read_plan(plan_path)
    robot = robot_for_plan(plan, str(plan_path))
    settings = [("none", 0.0), ("constant_velocity", 0.5), ("kalman", 0.5), ("kalman", 1.0)]
    rows = []
    for case in (1, 2, 3):
        trace = load_trace(ROOT / "examples" / "traces" / f"case{case}.csv")
        for predictor, horizon in settings:
            prediction = PredictionOverride(predictor, horizon) if horizon > 0 else None
            options = RunOptions(confirm_after=2.0, prediction=prediction)
            result = simulate(plan, robot, trace, SensorOptions(), options)
            seg5 = result.summary.segment(SEGMENT)
            stops = [e for e in result.events if e["type"] == "stop" and e["segment"] == SEGMENT]
            forearm = None
            if result.summary.prediction is not None:
                parts = result.summary.prediction.errors[0].parts
                forearm = next((p for p in parts if p.part == "forearm"), None)
            rows.append(
                {
                    "case": case,
                    "predictor": predictor,
                    "horizon": horizon,
                    "status": result.status,
                    "total_time": result.summary.total_time,
                    "segment5_time": seg5.duration if seg5 else math.nan,
                    "segment5_stops": seg5.stops if seg5 else 0,
                    "segment5_min_separation": seg5.min_separation if seg5 else math.nan,
                    "first_stop_separation": stops[0]["distance"] if stops else math.nan,
                    "controllers": " ".join(seg5.controllers_used) if seg5 else "",
                    "forearm_error_mean": forearm.mean if forearm else math.nan,
                    "forearm_hold_mean": forearm.hold_mean if forearm else math.nan,
                }
            )
    return rows


def _csv(rows: list[dict[str, Any]]) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buffer.getvalue()


def figures(rows: list[dict[str, Any]], out: Path) -> list[Path]:
    """One PNG per metric: a panel per operator, a line per (t, predictor) against the horizon."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    paths = []
    reactions = sorted({r["t"] for r in rows})
    colours = dict(zip(reactions, ("tab:blue", "tab:orange", "tab:green"), strict=False))
    styles = {"constant_velocity": "-o", "kalman": "--s"}
    for metric, label in METRICS.items():
        fig, axes = plt.subplots(1, len(OPERATORS), figsize=(10, 4), sharey=False)
        for ax, operator in zip(axes, OPERATORS, strict=True):
            for predictor in PREDICTORS:
                for t in reactions:
                    line = [
                        r
                        for r in rows
                        if r["operator"] == operator and r["predictor"] == predictor and r["t"] == t
                    ]
                    ax.plot(
                        [r["horizon"] for r in line],
                        [r[metric] for r in line],
                        styles[predictor],
                        color=colours[t],
                        markersize=4,
                        label=f"t = {t:g} m, {predictor}",
                    )
            ax.set_title(operator, fontsize=9)
            ax.set_xlabel("prediction horizon [s]")
            ax.set_ylabel(label)
            ax.grid(True, alpha=0.3)
        axes[-1].legend(fontsize=7)
        fig.suptitle(f"segment 5 of customization A: {label} against the horizon", fontsize=10)
        fig.tight_layout()
        path = out / f"{metric}.png"
        tmp = path.with_name(f".{path.name}.tmp")
        fig.savefig(tmp, format="png", dpi=110, metadata={"Software": None})
        plt.close(fig)
        tmp.replace(path)
        paths.append(path)
    return paths


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "prediction")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as folder:
        work = Path(folder)
        plan = work / "customization_a.plan.json"
        compile_task(ROOT / "examples" / "customization_a.yaml", plan)
        rows = sweep(plan, work, args.repeats)
        atomic_write_text(args.out / "study.csv", _csv(rows))
        trace_rows = traces(plan)
        atomic_write_text(args.out / "traces.csv", _csv(trace_rows))
    for path in figures(rows, args.out):
        print(path)
    print(args.out / "study.csv")
    print(args.out / "traces.csv")


if __name__ == "__main__":
    main()
