"""How the benchmarks measure: interleaved repeats, CPU and wall time, medians and p95.

Every timed call records the wall time (``time.perf_counter``) and the CPU time of the measured
work: ``time.process_time`` for work in this process (all its threads), ``RUSAGE_CHILDREN`` for a
command run as a child process (the child and every process it waited for). On a loaded machine
CPU time stands in for the wall time an idle machine would show; on an idle one both agree.
A call that raises (or a command that exits non-zero) is counted as a failure and not timed.
"""

from __future__ import annotations

import gc
import os
import resource
import subprocess
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
TASK_A = EXAMPLES / "customization_a.yaml"
TASK_B = EXAMPLES / "customization_b.yaml"
TASK_BLOCKED = ROOT / "benchmarks" / "tasks" / "customization_a_blocked.yaml"
CASE3 = EXAMPLES / "traces" / "case3.csv"


def paci() -> str:
    """The ``paci`` command of this environment."""
    import sys

    return str(Path(sys.executable).parent / "paci")


@dataclass
class Samples:
    """Wall and CPU times [s] of the successful calls of one case, and its failures."""

    wall: list[float] = field(default_factory=list)
    cpu: list[float] = field(default_factory=list)
    failures: int = 0
    errors: list[str] = field(default_factory=list)

    def summary(self, scale: float = 1.0) -> dict[str, Any]:
        """Median and p95 of wall and CPU time, times ``scale`` (1e3: ms)."""
        return {
            "wall": stats(self.wall, scale),
            "cpu": stats(self.cpu, scale),
            "repeats": len(self.wall),
            "failures": self.failures,
            **({"errors": self.errors[:3]} if self.errors else {}),
        }


def stats(values: Sequence[float], scale: float = 1.0) -> dict[str, float | int | None]:
    """Median, p95, p99, min and count of ``values`` times ``scale``."""
    if not values:
        return {"median": None, "p95": None, "count": 0}
    data = np.asarray(values, dtype=float) * scale
    return {
        "median": float(np.median(data)),
        "p95": float(np.percentile(data, 95)),
        "min": float(np.min(data)),
        "count": int(data.size),
    }


def timed(func: Callable[[], object], samples: Samples) -> object:
    """Call ``func`` once, appending its wall and CPU time (this process) to ``samples``."""
    gc.collect()
    cpu0, wall0 = time.process_time(), time.perf_counter()
    try:
        result = func()
    except Exception as error:  # a failure is counted, never timed
        samples.failures += 1
        samples.errors.append(f"{type(error).__name__}: {error}")
        return None
    samples.wall.append(time.perf_counter() - wall0)
    samples.cpu.append(time.process_time() - cpu0)
    return result


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def command(args: Sequence[str], samples: Samples, cwd: Path = ROOT) -> bool:
    """Run a whole command once; its wall time and the CPU time of it and its children."""
    env = {**os.environ, "COLUMNS": "100", "NO_COLOR": "1"}
    cpu0, wall0 = _children_cpu(), time.perf_counter()
    done = subprocess.run(list(args), cwd=cwd, check=False, capture_output=True, env=env)
    wall, cpu = time.perf_counter() - wall0, _children_cpu() - cpu0
    if done.returncode != 0:
        samples.failures += 1
        tail = done.stderr.decode(errors="replace").strip().splitlines()[-1:] or ["no stderr"]
        samples.errors.append(f"exit {done.returncode}: {tail[0]}")
        return False
    samples.wall.append(wall)
    samples.cpu.append(cpu)
    return True


def interleaved(
    cases: Mapping[str, Callable[[Samples], object]], repeats: int, warmup: int = 1
) -> dict[str, Samples]:
    """Run every case ``repeats`` times, one round of all cases after the other.

    Each case is called with its :class:`Samples` and must time itself (:func:`timed`,
    :func:`command`). The order of the cases rotates between rounds, so that no case always
    runs after the same neighbour; ``warmup`` untimed rounds come first.
    """
    names = list(cases)
    for _ in range(warmup):
        for name in names:
            cases[name](Samples())
    out = {name: Samples() for name in names}
    for round_ in range(repeats):
        shift = round_ % len(names)
        for name in names[shift:] + names[:shift]:
            cases[name](out[name])
    return out


def paired_ratio(top: Samples, bottom: Samples, basis: str = "cpu") -> dict[str, Any]:
    """Median and p95 of the per-round ratios top/bottom (interleaved rounds pair up)."""
    a, b = getattr(top, basis), getattr(bottom, basis)
    ratios = [x / y for x, y in zip(a, b, strict=False) if y > 0]
    return {**stats(ratios), "basis": basis}


def linear_fit(x: Sequence[float], y: Sequence[float]) -> dict[str, float]:
    """Least-squares line y = intercept + slope·x and its coefficient of determination R²."""
    xs, ys = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    slope, intercept = np.polyfit(xs, ys, 1)
    residual = ys - (intercept + slope * xs)
    total = float(np.sum((ys - ys.mean()) ** 2))
    r2 = 1.0 - float(np.sum(residual**2)) / total if total > 0 else 1.0
    return {"slope": float(slope), "intercept": float(intercept), "r2": r2}


@dataclass(frozen=True)
class Goal:
    """A figure's goal: ``value <op> target`` (op ``<=`` or ``>=``), in the figure's unit."""

    op: str
    target: float

    def met(self, value: float | None) -> bool | None:
        """Whether ``value`` meets the goal (``None``: nothing was measured)."""
        if value is None:
            return None
        return value <= self.target if self.op == "<=" else value >= self.target


def figure(
    what: str,
    unit: str,
    value: float | None,
    basis: str,
    goal: Goal | None = None,
    **details: Any,
) -> dict[str, Any]:
    """One figure of results.json: what it measures, its headline value, goal and details.

    Args:
        what: exactly what was measured, as the user runs it.
        unit: the unit of ``value`` and ``goal``.
        value: the headline (usually the median of CPU or wall time).
        basis: which statistic ``value`` is (e.g. ``"cpu median"``).
        goal: the issue's goal, or ``None`` (a figure kept for reference).
        details: distributions, counts, failures.
    """
    return {
        "what": what,
        "unit": unit,
        "value": value,
        "basis": basis,
        "goal": None if goal is None else f"{goal.op} {goal.target:g}",
        "met": None if goal is None else goal.met(value),
        **details,
    }
