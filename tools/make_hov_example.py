"""Regenerate examples/hov (make hov-example): recorded-style traces, volumes, a task.

Ten traces of the operator across customization A's transfer A→C with seeded variation
(whether, where, when and how long the forearm blocks the path); the volumes are built from the
first five, the last five are held out for `paci hov check`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from paci_cli.api import compile_task, robot_for_plan
from paci_cli.human.occupancy import build_grid, write_grid
from paci_cli.human.synth import Obstruction, synthesize
from paci_cli.human.trace import load_trace, write_trace

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "examples" / "hov"


def main() -> None:
    plan = compile_task(ROOT / "examples" / "customization_a.yaml")
    robot = robot_for_plan(plan, "customization_a")
    rng = np.random.default_rng(2016)
    paths = []
    for k in range(10):
        blocked = rng.uniform() < 0.7
        obstruction = (
            Obstruction(
                "transfer-A-C",
                at=float(rng.uniform(0.4, 0.6)),
                start=float(rng.uniform(0.0, 1.0)),
                duration=float(rng.uniform(1.0, 5.0)),
            )
            if blocked
            else None
        )
        path = OUT / f"trace{k:02d}.csv"
        write_trace(path, synthesize(plan, robot, obstruction, jitter=0.01, seed=k))
        paths.append(path)
    # the occupancy during the transfer's nominal time window
    from paci_cli.human.synth import nominal_timeline

    ids = [s.id for s in plan.segments]
    start, end = nominal_timeline(plan, 2.0)[ids.index("transfer-A-C")]
    grid = build_grid(
        [load_trace(p) for p in paths[:5]],
        0.04,
        [0.1, 0.3],
        exclude=("torso",),
        window=(start, end + 2.0),
    )
    write_grid(OUT / "volumes.yaml", grid)
    print(f"wrote {len(paths)} traces and {OUT / 'volumes.yaml'}")


if __name__ == "__main__":
    main()
