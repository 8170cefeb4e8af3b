"""Regenerate examples/hov (make hov-example): recorded-style traces, volumes, a task, the check.

Twenty traces of the operator during customization A's transfer A→C, with seeded variation:
in most of them the operator's forearm rests across the direct path (their habitual zone, a
little to one side or the other, arriving before the robot and staying several seconds); in
the others it stays away. The volumes are built from trace00..09 in the transfer's time
window; trace10..19 are held out. The tool then compiles ``examples/hov/task.yaml``, runs
``paci hov check`` on the held-out traces and writes its table into docs/hov.md (between the
``hov-check`` markers) and the figure docs/hov-check.png. Same seed, same files.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from paci_cli.api import check_hov, compile_task, robot_for_plan
from paci_cli.human.occupancy_build import build_grid, write_grid
from paci_cli.human.synth import Row, nominal_timeline, synthesize
from paci_cli.human.trace import load_trace, write_trace
from paci_cli.io import atomic_write_text

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "examples" / "hov"
DOC = ROOT / "docs" / "hov.md"
FIGURE = ROOT / "docs" / "hov-check.png"
SEGMENT = "transfer-A-C"
TRACES = 20
BUILD = 10
SEED = 2016
HABIT = 0.8
"""Probability that the operator's forearm is in its habitual zone during the transfer."""


HAND = (0.52, 0.0, 0.10)
"""Centre of the habitual zone: where the operator's hand rests across the direct path [m]."""
FOREARM = 0.26
"""The forearm's length [m] (the elbow lies towards the operator, +x)."""


def habitual(rows: list[Row], start: float, rng: np.random.Generator) -> list[Row]:
    """``rows`` with the forearm moved into its habitual zone for a while after ``start``."""
    arrive = start + float(rng.uniform(-1.5, 0.5))
    leave = arrive + float(rng.uniform(3.0, 9.0))
    offset = np.array([rng.uniform(-0.02, 0.02), rng.uniform(-0.015, 0.015), 0.0])
    hand = np.array(HAND) + offset
    elbow = hand + np.array([FOREARM, 0.0, 0.0])
    approach = 0.5
    out: list[Row] = []
    for time, part, coords, radius, event in rows:
        if part == "forearm" and arrive - approach < time < leave + approach:
            w = min(
                1.0, (time - (arrive - approach)) / approach, (leave + approach - time) / approach
            )
            rest = np.array(coords)
            noise = rng.uniform(-0.01, 0.01, 6)
            here = (1 - w) * rest + w * np.r_[hand, elbow] + noise
            coords = tuple(round(float(v), 4) for v in here)
        out.append((time, part, coords, radius, event))
    return out


def make_traces() -> list[Path]:
    """Write the traces and the volumes built from the first ones; return the traces' paths."""
    plan = compile_task(ROOT / "examples" / "customization_a.yaml")
    robot = robot_for_plan(plan, "customization_a")
    ids = [s.id for s in plan.segments]
    start_s, _ = nominal_timeline(plan, 2.0)[ids.index(SEGMENT)]
    rng = np.random.default_rng(SEED)
    paths = []
    for k in range(TRACES):
        rows = synthesize(plan, robot, None, jitter=0.01, seed=k)
        if rng.uniform() < HABIT:
            rows = habitual(rows, start_s, rng)
        path = OUT / f"trace{k:02d}.csv"
        write_trace(path, rows)
        paths.append(path)
    grid = build_grid(
        [load_trace(p) for p in paths[:BUILD]],
        0.04,
        [0.05, 0.15],
        exclude=("torso",),
        window=(round(start_s, 3), round(start_s + 20.0, 3)),
    )
    write_grid(OUT / "volumes.yaml", grid)
    return paths


def table(rows: list[dict[str, object]]) -> str:
    """The check's rows as a Markdown table."""
    lines = [
        "| candidate | nominal | stops | detours | predicted | simulated (95 % CI) | error | |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if "simulated" not in r:
            lines.append(f"| {r['label']} | {r['reason']} | | | | | | |")
            continue
        sim = r["simulated"]
        lines.append(
            f"| {r['label']} | {r['nominal']:.2f} | {r['predicted_stops']:.2f} / "
            f"{r['simulated_stops']:.2f} | {r['predicted_detours']:.2f} / "
            f"{r['simulated_detours']:.2f} | {r['predicted']:.2f} | {sim:.2f} "
            f"[{r['simulated_low']:.2f}, {r['simulated_high']:.2f}] | "
            f"{float(r['error']) * 100:.1f} % | "  # type: ignore[arg-type]
            + ", ".join(w for w, on in (("chosen", r["chosen"]), ("fastest", r["best"])) if on)
            + " |"
        )
    return "\n".join(lines)


def figure(rows: list[dict[str, object]]) -> None:
    """Predicted vs simulated per candidate, with the simulated mean's 95 % interval."""
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [r for r in rows if "simulated" in r]
    labels = [str(r["label"]) for r in rows]
    x = np.arange(len(rows))
    fig, ax = plt.subplots(figsize=(6.4, 3.6), dpi=100)
    predicted = [float(r["predicted"]) for r in rows]  # type: ignore[arg-type]
    simulated = [float(r["simulated"]) for r in rows]  # type: ignore[arg-type]
    low = [s - float(r["simulated_low"]) for s, r in zip(simulated, rows, strict=True)]  # type: ignore[arg-type]
    high = [float(r["simulated_high"]) - s for s, r in zip(simulated, rows, strict=True)]  # type: ignore[arg-type]
    ax.bar(x - 0.18, predicted, 0.36, label="predicted (building traces)", color="#4878a8")
    ax.bar(x + 0.18, simulated, 0.36, label="simulated (held-out traces)", color="#e0a040")
    ax.errorbar(x + 0.18, simulated, yerr=[low, high], fmt="none", ecolor="black", capsize=4)
    ax.set_xticks(x, labels)
    ax.set_ylabel(f"{SEGMENT} execution time [s]")
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title("paci hov check: predicted vs simulated per candidate", fontsize=10)
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", metadata={"Software": None})
    plt.close(fig)
    tmp = FIGURE.with_suffix(".png.tmp")
    tmp.write_bytes(buffer.getvalue())
    tmp.replace(FIGURE)


def main() -> None:
    """Regenerate the traces, the volumes, the check's table and figure."""
    paths = make_traces()
    plan_path = ROOT / "out" / "hov.plan.json"
    plan_path.parent.mkdir(exist_ok=True)
    compile_task(OUT / "task.yaml", plan_path)
    rows = check_hov(plan_path, SEGMENT, paths[BUILD:])
    text = DOC.read_text(encoding="utf-8")
    begin, end = "<!-- hov-check -->", "<!-- /hov-check -->"
    head, _, rest = text.partition(begin)
    _, _, tail = rest.partition(end)
    atomic_write_text(DOC, f"{head}{begin}\n{table(rows)}\n{end}{tail}")
    figure(rows)
    print(f"wrote {len(paths)} traces, {OUT / 'volumes.yaml'}, the table in {DOC} and {FIGURE}")


if __name__ == "__main__":
    main()
