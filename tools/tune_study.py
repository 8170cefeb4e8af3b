"""The paper's 900-execution Fig. 11 grid against a tuning study of the same budget.

Customization A's transfer segment (transfer-A-C) with the forearm of ``make sweep-paper``:
the grid is d = 0.02..0.10 m (5) × R = 0.05..0.25 m (9) × 20 repeats; the study searches the
same box with 45 trials × 20 repeats (TPE, seed 0). Both are judged by the same two
objectives (mean time of the completed executions, smallest separation of any execution).
Writes docs/tune-study.json (the fronts, their hypervolumes, which grid front points the
study's front matches or dominates) and docs/tune-front.png.

    .venv/bin/python tools/tune_study.py [--workers N] [--out out/tune-study]
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import resource
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SEGMENT = "transfer-A-C"


def _front(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    finite = [p for p in points if all(math.isfinite(v) for v in p)]
    return sorted(
        {p for p in finite if not any(q[0] <= p[0] and q[1] <= p[1] and q != p for q in finite)}
    )


def _hypervolume(points: list[tuple[float, float]], ref: tuple[float, float]) -> float:
    area, ceiling = 0.0, ref[1]
    for x, y in _front(points):
        if x < ref[0] and y < ceiling:
            area += (ref[0] - x) * (ceiling - y)
            ceiling = y
    return area


def main() -> None:
    """Run both campaigns and write the comparison."""
    from paci_cli.api import compile_task, run_sweep, run_tune
    from paci_cli.human.synth import Obstruction
    from paci_cli.sweep.executors import ProcessPool
    from paci_cli.sweep.study import SweepOptions
    from paci_cli.tune.objectives import metrics_of
    from paci_cli.tune.study import TuneOptions

    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=ROOT / "out" / "tune-study")
    parser.add_argument("--repeats", type=int, default=20)
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    plan = args.out / "a.plan.json"
    compile_task(ROOT / "examples" / "customization_a.yaml", plan)
    forearm = Obstruction(SEGMENT, at=0.5, start=1.0, duration=15.0, speed=0.2, distance=0.3)
    pool = ProcessPool(args.workers)

    began = time.perf_counter(), resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime
    run_sweep(
        plan,
        args.out / "grid",
        SweepOptions(
            segments=(SEGMENT,),
            grid=("d=0.02:0.10:5", "R=0.05:0.25:9"),
            repeats=args.repeats,
            seed=0,
            obstruction=forearm,
        ),
        pool,
    )
    by_point: dict[str, list[dict[str, str]]] = defaultdict(list)
    with (args.out / "grid" / "results.csv").open(encoding="utf-8") as handle:
        for row in csv.DictReader(handle):
            by_point[row["point"]].append(row)
    grid = []
    for rows in by_point.values():
        m = metrics_of(rows, 0.0)
        grid.append(
            {
                "d": float(rows[0]["d"]),
                "R": float(rows[0]["R"]),
                "time": m["time"],
                "min_separation": m["min_separation"],
                "failsafe_rate": m["failsafe_rate"],
            }
        )
    middle = time.perf_counter(), resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime
    db = args.out / "tune.db"
    db.unlink(missing_ok=True)
    trials = 45 * 20 // args.repeats
    result = run_tune(
        plan,
        TuneOptions(
            segments=(SEGMENT,),
            space=("d=0.02:0.10", "R=0.05:0.25"),
            trials=trials,
            repeats=args.repeats,
            seed=0,
            obstruction=forearm,
            storage=f"sqlite:///{db}",
        ),
        pool,
    )
    end = time.perf_counter(), resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime
    study = [
        {
            "trial": t.number,
            **t.params,
            "time": t.values[0],
            "min_separation": t.values[1],
            "failsafe_rate": t.user_attrs["paci_metrics"]["failsafe_rate"],
        }
        for t in result.study.trials
        if t.values
    ]
    g = [(p["time"], -p["min_separation"]) for p in grid]
    s = [(p["time"], -p["min_separation"]) for p in study]
    ref = (max(x for x, _ in g + s if math.isfinite(x)) + 1.0, 0.0)
    grid_front, study_front = _front(g), _front(s)
    matched = [p for p in grid_front if any(q[0] <= p[0] and q[1] <= p[1] for q in study_front)]
    report = {
        "executions": {"grid": len(grid) * args.repeats, "study": len(study) * args.repeats},
        "hypervolume_reference": {"time": ref[0], "min_separation": -ref[1]},
        "hypervolume": {"grid": _hypervolume(g, ref), "study": _hypervolume(s, ref)},
        "grid_front": [{"time": x, "min_separation": -y} for x, y in grid_front],
        "study_front": [{"time": x, "min_separation": -y} for x, y in study_front],
        "grid_front_points_matched_or_dominated": len(matched),
        "grid": grid,
        "study": study,
        "wall_s": {"grid": middle[0] - began[0], "study": end[0] - middle[0]},
        "worker_cpu_s": {"grid": middle[1] - began[1], "study": end[1] - middle[1]},
    }
    (ROOT / "docs" / "tune-study.json").write_text(json.dumps(report, indent=1) + "\n")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.scatter(
        [p["time"] for p in grid],
        [p["min_separation"] for p in grid],
        marker="s",
        facecolors="none",
        edgecolors="tab:blue",
        label="grid point (5 d × 9 R)",
    )
    ax.scatter(
        [p["time"] for p in study],
        [p["min_separation"] for p in study],
        marker="o",
        color="tab:orange",
        alpha=0.6,
        label=f"study trial ({len(study)})",
    )
    for front, colour, name in (
        (grid_front, "tab:blue", "grid front"),
        (study_front, "tab:orange", "study front"),
    ):
        ax.step(
            [x for x, _ in front], [-y for _, y in front], where="post", color=colour, label=name
        )
    ax.set_xlabel("mean execution time of completed executions [s]")
    ax.set_ylabel("smallest separation of any execution [m]")
    ax.set_title(f"transfer-A-C: {len(grid) * args.repeats} executions each")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(ROOT / "docs" / "tune-front.png", dpi=110, metadata={"Software": None})
    print(
        json.dumps(
            {
                k: report[k]
                for k in (
                    "executions",
                    "hypervolume",
                    "grid_front_points_matched_or_dominated",
                    "wall_s",
                    "worker_cpu_s",
                )
            },
            indent=1,
        )
    )


if __name__ == "__main__":
    main()
