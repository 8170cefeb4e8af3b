"""What the tuning tests share: the paper's transfer segment, its forearm, fronts, hypervolume."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

from paci_cli.human.synth import Obstruction
from paci_cli.tune.study import TuneOptions

SEGMENT = "transfer-A-C"
OBSTRUCT = "at=0.5,start=1.0,duration=15,speed=0.2,distance=0.3"
"""The forearm of `make sweep-paper` (docs/paper.md)."""
FOREARM = Obstruction(SEGMENT, at=0.5, start=1.0, duration=15.0, speed=0.2, distance=0.3)
SPACE = ("d=0.02:0.10", "R=0.05:0.25")
"""The box of the paper's Fig. 11 grid."""


def options(db: Path, **changes: object) -> TuneOptions:
    base = TuneOptions(
        segments=(SEGMENT,),
        space=SPACE,
        trials=4,
        repeats=2,
        batch=2,
        seed=3,
        obstruction=FOREARM,
        storage=f"sqlite:///{db}",
    )
    return replace(base, **changes)  # type: ignore[arg-type]


def front(points: Sequence[tuple[float, float]]) -> list[tuple[float, float]]:
    """The non-dominated (cost, cost) points, both minimised."""
    finite = [p for p in points if all(math.isfinite(v) for v in p)]
    return sorted(
        {p for p in finite if not any(q[0] <= p[0] and q[1] <= p[1] and q != p for q in finite)}
    )


def hypervolume(points: Sequence[tuple[float, float]], ref: tuple[float, float]) -> float:
    """The area (both minimised) the points dominate inside the box up to ``ref``."""
    area, ceiling = 0.0, ref[1]
    for x, y in front(points):
        if x < ref[0] and y < ceiling:
            area += (ref[0] - x) * (ceiling - y)
            ceiling = y
    return area


def trials_of(study) -> list[tuple[int, str, dict[str, float], tuple[float, ...] | None]]:
    """(number, state, params, values) of every trial, by number."""
    return [
        (t.number, t.state.name, dict(t.params), tuple(t.values) if t.values else None)
        for t in sorted(study.get_trials(), key=lambda t: t.number)
    ]
