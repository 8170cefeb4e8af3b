"""paci benchmarks: `make bench` runs them all and writes benchmarks/results.json.

Each figure is the median of repeated runs on this machine; the goals come from the issues.
Timings are measured here, never asserted in tests.
"""

from __future__ import annotations

import argparse
import contextlib
import itertools
import json
import platform
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "customization_a.yaml"


def _wall(cmd: list[str], repeats: int) -> dict[str, float]:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        subprocess.run(cmd, cwd=ROOT, check=False, capture_output=True)
        times.append(time.perf_counter() - start)
    return {"median_s": statistics.median(times), "min_s": min(times), "runs": repeats}


def _per_call_us(func: Callable[[], object], calls: int) -> float:
    samples = []
    for _ in range(5):
        start = time.perf_counter()
        for _ in range(calls):
            func()
        samples.append((time.perf_counter() - start) / calls * 1e6)
    return statistics.median(samples)


def bench_cli(repeats: int) -> dict[str, object]:
    paci = str(Path(sys.executable).parent / "paci")
    return {
        "help_wall": {**_wall([paci, "--help"], repeats), "goal_s": 0.3},
        "validate_customization_a_wall": {
            **_wall([paci, "validate", str(EXAMPLE)], repeats),
            "goal_s": 1.0,
        },
    }


def bench_kinematics() -> dict[str, object]:
    from paci_cli.kin.collision import CapsuleSet, CollisionWorld, DistanceQuery
    from paci_cli.kin.ik import IkFailed, solve_ik
    from paci_cli.kin.robot import load_robot
    from paci_cli.robots import builtin_description
    from paci_cli.spec.configurations import obstacle_shapes
    from paci_cli.spec.load import load_task

    robot = load_robot(builtin_description("edo"))
    scene = load_task(EXAMPLE).task.scene
    world = CollisionWorld(robot, obstacle_shapes(scene))
    rng = np.random.default_rng(0)
    configurations = [rng.uniform(robot.lower, robot.upper) for _ in range(256)]
    index = iter(range(10**9))

    def next_q() -> np.ndarray:
        return configurations[next(index) % len(configurations)]

    human = CapsuleSet(
        starts=np.array([[0.45, -0.3, 0.12], [0.8, 0.0, 0.0]]),
        ends=np.array([[0.45, 0.0, 0.12], [0.8, 0.0, 0.6]]),
        radii=np.array([0.045, 0.18]),
    )
    query = DistanceQuery(robot)
    targets = [robot.tool_pose(q) for q in configurations[:40]]
    ik_times = []
    for target in targets:
        start = time.perf_counter()
        with contextlib.suppress(IkFailed):  # an unreachable sample still costs its time
            solve_ik(robot, target, np.zeros(robot.nq))
        ik_times.append((time.perf_counter() - start) * 1e3)
    return {
        "fk_us": _per_call_us(lambda: robot.tool_pose(next_q()), 2000),
        "collision_check_us": _per_call_us(lambda: world.in_collision(next_q()), 2000),
        "collision_pairs": len(world.geometry.collisionPairs),
        "distance_to_2_capsules_us": _per_call_us(lambda: query.min_distance(next_q(), human), 500),
        "ik_ms_median": statistics.median(ik_times),
        "ik_ms_p90": float(np.percentile(ik_times, 90)),
    }


def bench_compile(repeats: int) -> dict[str, object]:
    from paci_cli.compile.pipeline import CompileOptions, compile_loaded
    from paci_cli.spec.load import load_task

    out: dict[str, object] = {}
    for name in ("customization_a", "customization_b"):
        loaded = load_task(ROOT / "examples" / f"{name}.yaml")
        compile_loaded(loaded)  # warm: imports, robot model cache
        totals, stages, per_segment = [], [], []
        for _ in range(max(5, repeats)):
            plan = compile_loaded(loaded, CompileOptions(seed=1))
            totals.append(plan.timings["total_s"] * 1e3)
            stages.append(plan.timings)
            per_segment.append(
                [
                    (s.stats.ik_s + s.stats.planning_s + s.stats.shortening_s + s.stats.retiming_s)
                    * 1e3
                    for s in plan.segments
                ]
            )
        out[f"{name}_warm"] = {
            "total_ms_median": statistics.median(totals),
            "total_ms_min": min(totals),
            "runs": len(totals),
            "goal_ms": 80.0,
            "stages_ms_median": {
                k: statistics.median(t[k] for t in stages) * 1e3 for k in stages[0]
            },
            "per_segment_ms_median": statistics.median(
                statistics.median(run) for run in per_segment
            ),
            "segments": len(plan.segments),
        }
    blocked = load_task(ROOT / "tests" / "corpus" / "compile" / "blocked.yaml")
    ratios = []
    for seed in range(1, 11):
        plan = compile_loaded(blocked, CompileOptions(seed=seed))
        across = plan.segments[1].stats
        ratios.append(across.path_length / across.straight_length)
    out["blocked_path_length_ratio"] = {
        "median": statistics.median(ratios),
        "max": max(ratios),
        "seeds": 10,
        "goal": 1.3,
        "task": "tests/corpus/compile/blocked.yaml segment 'across' (RRTConnect)",
    }
    return out


def bench_compile_cli(repeats: int) -> dict[str, object]:
    import tempfile

    paci = str(Path(sys.executable).parent / "paci")
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [paci, "compile", str(EXAMPLE), "-o", f"{tmp}/plan.json", "--quiet"]
        return {"cold_cli_customization_a": {**_wall(cmd, repeats), "goal_s": 2.0}}


def bench_run(repeats: int) -> dict[str, object]:
    import tempfile

    from paci_cli.api import compile_task, robot_for_plan
    from paci_cli.backends.sim import SimBackend
    from paci_cli.human.sensor import EmulatedSensor, SensorOptions
    from paci_cli.human.synth import Obstruction, synthesize
    from paci_cli.human.trace import load_trace, write_trace
    from paci_cli.kin.collision import DistanceQuery
    from paci_cli.plan.model import CostRef
    from paci_cli.run.loop import RunOptions, run_plan
    from paci_cli.run.recorder import RunRecorder

    tmp = Path(tempfile.mkdtemp())
    plan = compile_task(EXAMPLE, tmp / "a.plan.json")
    robot = robot_for_plan(plan, "plan")
    trace_path = ROOT / "examples" / "traces" / "case3.csv"
    trace = load_trace(trace_path)
    options = RunOptions(confirm_after=2.0)

    def once(record: bool):
        recorder = RunRecorder(tmp / "run", robot.joint_names) if record else None
        began = time.perf_counter()
        result = run_plan(
            plan,
            robot,
            EmulatedSensor(trace),
            trace.estops(),
            trace.confirms(),
            SimBackend(),
            options,
            recorder,
        )
        return result, time.perf_counter() - began

    once(False)
    runs = {record: [once(record) for _ in range(max(3, repeats))] for record in (True, False)}
    out: dict[str, object] = {}
    for record, label in ((True, "with_run_directory"), (False, "without_recording")):
        best_result, best_wall = min(runs[record], key=lambda r: r[1])
        out[f"case3_sim_over_wall_{label}"] = best_result.summary["total_time"] / best_wall
    result = runs[True][0][0]
    planned = set(result.context.planned_cycles)
    cycles = [t * 1e6 for i, t in enumerate(result.context.cycle_times) if i not in planned]
    out["case3_sim_over_wall_goal"] = 500.0
    out["cycle_us_outside_replans"] = {
        "p50": float(np.percentile(cycles, 50)),
        "p99": float(np.percentile(cycles, 99)),
        "goal_p99": 100.0,
        "cycles": len(cycles),
    }
    # online planning latency: long obstructions of segment 5 at several places and seeds,
    # with the default costs (reconnect) and with replan made the cheaper way around
    latencies: dict[str, list[float]] = {"reconnect": [], "replan": []}
    replan_first = plan.model_copy(deep=True)
    segment = next(s for s in replan_first.segments if s.id == "transfer-A-C")
    segment.behavior.costs["replan"] = CostRef(base=2.5, dist=0.15, delay=0.0)
    for seed in range(10):
        at = 0.3 + 0.04 * seed
        rows = synthesize(plan, robot, Obstruction("transfer-A-C", at=at, start=0.5, duration=15.0))
        write_trace(tmp / "long.csv", rows)
        long = load_trace(tmp / "long.csv")
        for subject in (plan, replan_first):
            result = run_plan(
                subject,
                robot,
                EmulatedSensor(long, SensorOptions(seed=seed)),
                [],
                long.confirms(),
                SimBackend(),
                RunOptions(confirm_after=2.0, seed=seed),
            )
            for kind, latency in result.context.plan_latencies:
                latencies[kind].append(latency * 1e3)
    for kind, values in latencies.items():
        out[f"{kind}_latency_ms"] = {
            "p50": float(np.percentile(values, 50)) if values else None,
            "p95": float(np.percentile(values, 95)) if values else None,
            "count": len(values),
            "goal_p95": 15.0,
        }
    query = DistanceQuery(robot, 0.026)
    reading = EmulatedSensor(trace).read(10.0)
    query.set_capsules(reading.capsules)
    home = np.array(plan.robot.home)
    out["separation_query_us"] = _per_call_us(lambda: query.distance(home), 5000)
    out["separation_query_parts"] = len(reading.names)
    return out


PAPER_OBSTRUCTION = {"at": 0.5, "start": 1.0, "duration": 15.0, "speed": 0.2, "distance": 0.3}
"""The approaching forearm of ``make sweep-paper``."""


def _rows_idle_vs_loaded(plan: Path, tmp: Path, grid: tuple[str, ...], repeats: int) -> dict:
    """The same sweep idle and beside two CPU-burning processes: do the rows differ?"""
    import subprocess

    from paci_cli.api import run_sweep
    from paci_cli.human.synth import Obstruction
    from paci_cli.sweep.executors import ProcessPool
    from paci_cli.sweep.results import read_rows
    from paci_cli.sweep.study import SweepOptions

    options = SweepOptions(
        segments=("transfer-A-C",),
        grid=grid,
        repeats=repeats,
        obstruction=Obstruction("transfer-A-C", **PAPER_OBSTRUCTION),
    )
    run_sweep(plan, tmp / "idle", options, ProcessPool(2))
    burners = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(2)]
    try:
        run_sweep(plan, tmp / "loaded", options, ProcessPool(2))
    finally:
        for burner in burners:
            burner.kill()
            burner.wait()
    idle, loaded = (read_rows(tmp / name / "results.csv") for name in ("idle", "loaded"))
    differ = sum(1 for x, y in zip(idle, loaded, strict=True) if x != y)
    same = (tmp / "idle" / "results.csv").read_bytes() == (
        tmp / "loaded" / "results.csv"
    ).read_bytes()
    return {"rows": len(idle), "rows_differing": differ, "identical_bytes": same}


def bench_sweep() -> dict[str, object]:
    import tempfile

    from paci_cli.api import compile_task, run_sweep
    from paci_cli.human.synth import Obstruction
    from paci_cli.sweep.executors import InProcess, ProcessPool
    from paci_cli.sweep.study import SweepOptions

    tmp = Path(tempfile.mkdtemp())
    plan = tmp / "a.plan.json"
    compile_task(EXAMPLE, plan)
    approach = Obstruction("transfer-A-C", **PAPER_OBSTRUCTION)
    paper = ["d=0.02:0.10:5", "R=0.05:0.25:9"]
    began = time.perf_counter()
    campaign = run_sweep(
        plan,
        tmp / "paper",
        SweepOptions(
            segments=("transfer-A-C",), grid=tuple(paper), repeats=20, obstruction=approach
        ),
        ProcessPool(2),
    )
    wall = time.perf_counter() - began
    counts = {k: sum(int(r[k]) for r in campaign.summary) for k in ("completed", "failsafe")}
    subset = ["d=0.02:0.10:5", "R=0.05:0.25:9"]
    timings = {}
    for workers, executor in ((1, InProcess()), (2, ProcessPool(2))):
        began = time.perf_counter()
        run_sweep(
            plan,
            tmp / f"w{workers}",
            SweepOptions(
                segments=("transfer-A-C",), grid=tuple(subset), repeats=2, obstruction=approach
            ),
            executor,
        )
        timings[workers] = time.perf_counter() - began
    return {
        "paper_campaign_900_wall_s_2_workers": wall,
        "paper_campaign_goal_s": 15.0,
        "executions_per_s": 900 / wall,
        "paper_campaign_executions": {**counts, "other": 900 - sum(counts.values())},
        "speedup_2_over_1_workers_90_executions": timings[1] / timings[2],
        "wall_s_90_executions": timings,
        "idle_vs_two_busy_processes_90_executions": _rows_idle_vs_loaded(
            plan, tmp / "load", tuple(subset), 2
        ),
    }


def bench_edo() -> dict[str, object]:
    import tempfile

    sys.path.insert(0, str(ROOT))
    from paci_cli.api import compile_task, send_to_edo
    from paci_cli.backends.edo import EdoOptions
    from tests.edo.emulator import Emulator

    plan = Path(tempfile.mkdtemp()) / "a.plan.json"
    compile_task(EXAMPLE, plan)
    emulator = Emulator(move_time=0.0)
    port = emulator.start()
    timeline: list[tuple[str, float]] = []
    try:
        began = time.perf_counter()
        sent = send_to_edo(
            plan, "127.0.0.1", port, resolution=20, options=EdoOptions(), timeline=timeline
        )
        wall = time.perf_counter() - began
    finally:
        emulator.stop()
    moves = len(emulator.moves)
    gaps = [
        (t_next - t) * 1e3
        for (kind, t), (next_kind, t_next) in itertools.pairwise(timeline)
        if kind == "ack" and next_kind == "publish"
    ]
    return {
        "commands_per_s_against_emulator": moves / wall,
        "moves": moves,
        "steps": sent,
        "ack_to_next_publish_ms_median": statistics.median(gaps) if gaps else None,
        "ack_to_next_publish_ms_p95": float(np.percentile(gaps, 95)) if gaps else None,
    }


def bench_hov() -> dict[str, object]:
    import tempfile

    from paci_cli.api import check_hov, compile_task

    plan = Path(tempfile.mkdtemp()) / "hov.plan.json"
    compiled = compile_task(ROOT / "examples" / "hov" / "task.yaml", plan)
    segment = next(s for s in compiled.segments if s.id == "transfer-A-C")
    held_out = [ROOT / "examples" / "hov" / f"trace{k:02d}.csv" for k in range(5, 10)]
    rows = check_hov(plan, "transfer-A-C", held_out)
    chosen = next(r for r in rows if r["chosen"])
    return {
        "prediction_error_chosen": chosen["error"],
        "prediction_error_goal": 0.10,
        "chosen_was_best": chosen["best"],
        "candidates": rows,
        "hov_task_warm_compile_ms": _warm_compile_ms(ROOT / "examples" / "hov" / "task.yaml"),
        "same_task_user_defined_warm_compile_ms": _warm_compile_ms(EXAMPLE),
        "chosen_candidate_planning_ms": (
            segment.stats.planning_s + segment.stats.shortening_s + segment.stats.retiming_s
        )
        * 1e3,
    }


def _warm_compile_ms(task: Path) -> float:
    from paci_cli.compile.pipeline import compile_loaded
    from paci_cli.spec.load import load_task

    loaded = load_task(task)
    compile_loaded(loaded)
    return statistics.median(compile_loaded(loaded).timings["total_s"] * 1e3 for _ in range(5))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results.json")
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    results = {
        "machine": {
            "python": platform.python_version(),
            "processor": platform.processor() or platform.machine(),
            "cpus": __import__("os").cpu_count(),
        },
        "foundation": {**bench_cli(args.repeats), "kinematics": bench_kinematics()},
        "compile": {**bench_compile(args.repeats), **bench_compile_cli(args.repeats)},
        "run": bench_run(args.repeats),
        "sweep": bench_sweep(),
        "edo": bench_edo(),
        "hov": bench_hov(),
    }
    from paci_cli.io import atomic_write_text

    atomic_write_text(args.out, json.dumps(results, indent=2) + "\n")
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
