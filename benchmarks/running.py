"""Run figures in one warm process: case 3 with its run directory, control cycles, online planning.

Everything goes through ``paci_cli.api.run_plan_files`` (plan file and trace file in, run
directory out), as ``paci run`` calls it.
"""

from __future__ import annotations

import tempfile
from itertools import count
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.measure import CASE3, TASK_A, Goal, Samples, figure, interleaved, stats, timed

SEGMENT = "transfer-A-C"
RADII = (0.05, 0.10, 0.15, 0.20, 0.25)
"""Inflation radii R [m] of the latency figures (d = t - R = 0.05 m: t = R + 0.05)."""
APPROACH = {"start": 1.0, "duration": 15.0, "speed": 0.2, "distance": 0.3}
"""The forearm of ``make sweep-paper``, approaching the path (odd seeds of the latency runs)."""


def case3_figures(repeats: int) -> dict[str, Any]:
    """Case 3 (``paci run``'s work, run directory written): simulated / time, control cycles."""
    from paci_cli.api import compile_task, run_plan_files
    from paci_cli.run.loop import RunOptions

    results: list[Any] = []
    with tempfile.TemporaryDirectory() as folder:
        tmp = Path(folder)
        plan = tmp / "a.plan.json"
        compile_task(TASK_A, plan)
        numbers = count()

        def once(samples: Samples) -> None:
            out = tmp / f"case3-{next(numbers)}"
            result = timed(
                lambda: run_plan_files(plan, CASE3, out, RunOptions(confirm_after=2.0)), samples
            )
            if result is not None:
                results.append(result)

        runs = interleaved({"case3": once}, repeats)
    simulated = results[-1].summary.total_time if results else None
    times = runs["case3"]
    over_cpu = [simulated / t for t in times.cpu if t > 0] if simulated else []
    over_wall = [simulated / t for t in times.wall if t > 0] if simulated else []
    cycles: list[float] = []
    for result in results[1:]:  # every timed repeat's cycles (the first run was the warm-up)
        diagnostics = result.context.diagnostics
        planned = set(diagnostics.planned_cycles)
        cycles += [t for i, t in enumerate(diagnostics.cycle_times) if i not in planned]
    cycle_stats = stats(cycles, 1e6)
    p99 = float(np.percentile(np.asarray(cycles) * 1e6, 99)) if cycles else None
    return {
        "case3_simulated_over_time": figure(
            "simulated time of case 3 / the time of `api.run_plan_files(A.plan.json, case3.csv, "
            "DIR)` (plan and trace read, run directory written), per repeat",
            "×",
            float(np.median(over_cpu)) if over_cpu else None,
            "median over cpu time",
            Goal(">=", 1000.0),
            over_wall=stats(over_wall),
            over_cpu=stats(over_cpu),
            simulated_s=simulated,
            status=results[-1].status if results else None,
            **times.summary(),
        ),
        "cycle_outside_replans": figure(
            "wall time of one 100 Hz control cycle of case 3 with recording on, cycles that "
            "computed an online plan left out (RunDiagnostics.cycle_times), every repeat",
            "µs p99",
            p99,
            "p99 of wall",
            Goal("<=", 40.0),
            p50=cycle_stats["median"],
            p95=cycle_stats["p95"],
            cycles=cycle_stats["count"],
            runs=len(results) - 1,
        ),
    }


def _variants(plan_path: Path, folder: Path, radii: tuple[float, ...]) -> dict[str, Path]:
    """Plan files of A at each R (d = t - R = 0.05 m), default costs and replan made cheaper."""
    from paci_cli.api import read_plan
    from paci_cli.plan.io import write_plan
    from paci_cli.plan.model import CostRef
    from paci_cli.sweep.execution import at_point

    base = read_plan(plan_path)
    out: dict[str, Path] = {}
    for r in radii:
        plan = at_point(base, {"d": 0.05, "R": r})
        out[f"reconnect-first R={r:g}"] = folder / f"reconnect-{r:g}.plan.json"
        write_plan(plan, out[f"reconnect-first R={r:g}"])
        replan = plan.model_copy(deep=True)
        segment = next(s for s in replan.segments if s.id == SEGMENT)
        segment.behavior.costs["replan"] = CostRef(base=2.5, dist=0.15, delay=0.0)
        out[f"replan-first R={r:g}"] = folder / f"replan-{r:g}.plan.json"
        write_plan(replan, out[f"replan-first R={r:g}"])
    return out


def online_latency(seeds: int = 20, radii: tuple[float, ...] = RADII) -> dict[str, Any]:
    """Every replan/reconnect attempt's measured latency, failed attempts included.

    Obstructions of transfer-A-C at ``seeds`` places along it (even seeds: a forearm lying
    across the path 0.5 s into the segment for 15 s; odd seeds: the campaign's forearm
    approaching at 0.2 m/s from 0.3 m), each run at every R (d = t - R = 0.05 m) with the
    plan's costs (reconnect first) and with replan made the cheaper way round.
    """
    from paci_cli.api import compile_task, run_plan_files, synthesize_trace
    from paci_cli.human.sensor import SensorOptions
    from paci_cli.human.synth import Obstruction
    from paci_cli.run.loop import RunOptions

    walls: dict[str, list[float]] = {"replan": [], "reconnect": []}
    failed: dict[str, int] = {"replan": 0, "reconnect": 0}
    simulated: list[float] = []
    fit_rows: list[tuple[float, float, float]] = []
    fit_walls: list[float] = []
    runs = 0
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        plan = folder / "a.plan.json"
        compile_task(TASK_A, plan)
        variants = _variants(plan, folder, radii)
        for seed in range(seeds):
            trace = folder / f"long{seed}.csv"
            at = 0.3 + 0.4 * (seed % 10) / 10
            if seed % 2:
                obstruction = Obstruction(SEGMENT, at=at, **APPROACH)
            else:
                obstruction = Obstruction(SEGMENT, at=at, start=0.5, duration=15.0)
            synthesize_trace(plan, trace, obstruction)
            for variant in variants.values():
                result = run_plan_files(
                    variant,
                    trace,
                    None,
                    RunOptions(confirm_after=2.0, seed=seed),
                    SensorOptions(seed=seed),
                )
                runs += 1
                attempts = [e for e in result.events if e["type"] in ("replan", "reconnect")]
                for (kind, ok, wall), event in zip(
                    result.context.diagnostics.planning, attempts, strict=True
                ):
                    walls[kind].append(wall)
                    failed[kind] += not ok
                    fit_rows.append((1.0, event["validity_checks"], event["gridpoints"]))
                    fit_walls.append(wall)
                    simulated.append(event["latency"])
    every = walls["replan"] + walls["reconnect"]
    both = stats(every, 1e3)
    out: dict[str, Any] = {
        "online_planning_latency": figure(
            "measured wall time of every online replan/reconnect attempt, failed attempts "
            f"included: {seeds} obstructions of {SEGMENT} × R in "
            f"{', '.join(f'{r:g}' for r in radii)} m × (reconnect first, replan first)",
            "ms p95",
            both["p95"],
            "p95 of wall",
            Goal("<=", 8.0),
            p50=both["median"],
            attempts=both["count"],
            failed=sum(failed.values()),
            runs=runs,
        )
    }
    for kind in ("replan", "reconnect"):
        part = stats(walls[kind], 1e3)
        out[f"{kind}_latency"] = figure(
            f"the same, {kind} attempts only (failed included)",
            "ms p95",
            part["p95"],
            "p95 of wall",
            Goal("<=", 8.0),
            p50=part["median"],
            attempts=part["count"],
            failed=failed[kind],
        )
    sim = stats(simulated, 1e3)
    out["simulated_planning_latency_ms"] = {
        **sim,
        "what": "the latency the run simulates for the same attempts (run/latency.py's model)",
    }
    out["latency_model_fit"] = fit_latency_model(fit_rows, fit_walls)
    return out


def fit_latency_model(rows: list[tuple[float, float, float]], walls: list[float]) -> Any:
    """Least-squares setup [ms], cost per check [µs] and per gridpoint [µs] of online attempts.

    The same meaning as before (docs cite ``run.latency_model_fit``): the measured wall time of
    every attempt, failed ones included, against its validity checks and gridpoints.
    """
    from paci_cli.run.latency import LatencyModel

    if len(rows) < 3:
        return None
    coef, *_ = np.linalg.lstsq(np.array(rows), np.array(walls), rcond=None)
    model = LatencyModel()
    return {
        "attempts": len(rows),
        "fitted": {
            "setup_ms": coef[0] * 1e3,
            "check_us": coef[1] * 1e6,
            "gridpoint_us": coef[2] * 1e6,
        },
        "model": {
            "setup_ms": model.setup * 1e3,
            "check_us": model.per_check * 1e6,
            "gridpoint_us": model.per_gridpoint * 1e6,
        },
    }
