"""Compile figures in one warm process: what ``paci compile`` does after its imports."""

from __future__ import annotations

import statistics
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

from benchmarks.baseline import Baseline
from benchmarks.measure import (
    EXAMPLES,
    ROOT,
    TASK_A,
    TASK_B,
    TASK_BLOCKED,
    Goal,
    Samples,
    figure,
    interleaved,
    linear_fit,
    paired_ratio,
    timed,
)

HOV_TASK = EXAMPLES / "hov" / "task.yaml"


def _file_to_plan(task: Path, out: Path) -> Callable[[Samples], object]:
    from paci_cli.api import compile_task

    return lambda s: timed(lambda: compile_task(task, out), s)


def _loaded(task: Path) -> Callable[[Samples], object]:
    from paci_cli.compile.pipeline import CompileOptions, compile_loaded
    from paci_cli.spec.load import load_task

    loaded = load_task(task)
    return lambda s: timed(lambda: compile_loaded(loaded, CompileOptions(seed=1)), s)


def _stages_ms(task: Path) -> dict[str, float]:
    """The compile's own stage timings [ms] (diagnostics of one compile)."""
    from paci_cli.api import compile_task

    timings = getattr(compile_task(task), "timings", None) or {}
    return {k: v * 1e3 for k, v in timings.items()}


def compile_task_figures(name: str, task: Path, repeats: int, goals: bool) -> dict[str, Any]:
    """File → plan, loaded task → plan, and the direct baseline on the same motions, interleaved.

    Args:
        name: label of the task in the results.
        task: the task file.
        repeats: interleaved rounds.
        goals: attach the issue's goals (customization A's figures).
    """
    from paci_cli.api import compile_task

    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "plan.json"
        plan = compile_task(task, out)
        baseline = Baseline(task, plan)
        runs = interleaved(
            {
                "file": _file_to_plan(task, out),
                "loaded": _loaded(task),
                "baseline": lambda s: timed(baseline.run, s),
            },
            repeats,
        )
    file, loaded, base = (runs[k].summary(1e3) for k in ("file", "loaded", "baseline"))
    ratio = paired_ratio(runs["loaded"], runs["baseline"])
    planned = [s.id for s in plan.segments if s.stats.planner is not None]
    rel = task.relative_to(ROOT)
    return {
        f"warm_file_to_plan_{name}": figure(
            f"`api.compile_task({rel}, PLAN)` in a warm process: read and validate the task, "
            "compile, write the plan file (what `paci compile` does after its imports)",
            "ms",
            file["cpu"]["median"],
            "cpu median",
            Goal("<=", 60.0) if goals else None,
            **file,
        ),
        f"warm_loaded_{name}": figure(
            f"compile of {rel} already loaded (`compile_loaded`), no file read or written",
            "ms",
            loaded["cpu"]["median"],
            "cpu median",
            None,
            **loaded,
            stages_ms=_stages_ms(task),
        ),
        f"baseline_{name}": figure(
            f"direct pinocchio/coal/OMPL/toppra pipeline on the {len(baseline.motions)} motions "
            f"of {rel}'s plan (benchmarks/baseline.py)",
            "ms",
            base["cpu"]["median"],
            "cpu median",
            None,
            ompl_motions=baseline.planned,
            **base,
        ),
        f"warm_loaded_over_baseline_{name}": figure(
            f"compile of the loaded {rel} / the direct baseline, per interleaved round",
            "×",
            ratio["median"],
            "paired cpu ratio median",
            Goal("<=", 1.1) if goals else None,
            p95=ratio["p95"],
            rounds=ratio["count"],
            segments=len(plan.segments),
            segments_planned_by_ompl=planned,
        ),
    }


def _repeated_task(copies: int, folder: Path) -> Path:
    """Customization A with its 19 segments repeated ``copies`` times (it ends at home)."""
    data = yaml.safe_load(TASK_A.read_text())
    segments = data["segments"]
    data["segments"] = [
        {**s, "id": f"{s['id']}-{k}"} for k in range(1, copies + 1) for s in segments
    ]
    path = folder / f"a_x{copies}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def per_segment_slope(repeats: int, copies: tuple[int, ...] = (1, 2, 3, 4)) -> dict[str, Any]:
    """Compile cost per segment: a line fitted to the loaded compile of A repeated 1..4 times."""
    from paci_cli.spec.load import load_task

    with tempfile.TemporaryDirectory() as folder:
        tasks = {k: _repeated_task(k, Path(folder)) for k in copies}
        sizes = {k: len(load_task(p).task.segments) for k, p in tasks.items()}
        runs = interleaved({str(k): _loaded(p) for k, p in tasks.items()}, repeats)
    x = [sizes[k] for k in copies]
    y = [statistics.median(runs[str(k)].cpu) * 1e3 for k in copies]
    fit = linear_fit(x, y)
    return figure(
        "slope of the loaded compile's CPU time [ms] against the number of segments "
        "(customization A repeated 1..4 times), least squares over the medians",
        "ms/segment",
        fit["slope"],
        "fitted slope",
        Goal("<=", 2.5),
        r2=fit["r2"],
        intercept_ms=fit["intercept"],
        segments=x,
        cpu_ms_median=y,
        failures=sum(runs[str(k)].failures for k in copies),
    )


def hov_ratio(repeats: int) -> dict[str, Any]:
    """The HOV task (A with transfer-A-C around the volumes) vs A itself, file → plan."""
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "plan.json"
        runs = interleaved(
            {"hov": _file_to_plan(HOV_TASK, out), "a": _file_to_plan(TASK_A, out)}, repeats
        )
    ratio = paired_ratio(runs["hov"], runs["a"])
    return figure(
        "`api.compile_task` of examples/hov/task.yaml / of customization A (the same task "
        "without volumes), per interleaved round, warm process",
        "×",
        ratio["median"],
        "paired cpu ratio median",
        Goal("<=", 2.0),
        p95=ratio["p95"],
        hov_ms=runs["hov"].summary(1e3),
        a_ms=runs["a"].summary(1e3),
    )


def blocked_path_length_ratio(seeds: int = 10) -> dict[str, Any]:
    """Path length / straight length of the RRTConnect segment of the corpus' blocked task."""
    from paci_cli.compile.pipeline import CompileOptions, compile_loaded
    from paci_cli.spec.load import load_task

    blocked = load_task(ROOT / "tests" / "corpus" / "compile" / "blocked.yaml")
    ratios = []
    for seed in range(1, seeds + 1):
        across = compile_loaded(blocked, CompileOptions(seed=seed)).segments[1].stats
        ratios.append(across.path_length / across.straight_length)
    return figure(
        "joint path length / straight-line length of segment 'across' of "
        "tests/corpus/compile/blocked.yaml (RRTConnect), over seeds 1..N",
        "ratio",
        statistics.median(ratios),
        "median over seeds",
        Goal("<=", 1.3),
        max=max(ratios),
        seeds=seeds,
    )


def compile_figures(repeats: int) -> dict[str, Any]:
    """File → plan, loaded, baseline and ratio for A (with goals), the OMPL task and B."""
    return {
        **compile_task_figures("a", TASK_A, repeats, goals=True),
        **compile_task_figures("a_blocked", TASK_BLOCKED, repeats, goals=False),
        **compile_task_figures("b", TASK_B, max(2, repeats // 2), goals=False),
    }
