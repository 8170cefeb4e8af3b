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
        out[f"case3_sim_over_wall_{label}"] = best_result.summary.total_time / best_wall
    result = runs[True][0][0]
    diagnostics = result.context.diagnostics
    planned = set(diagnostics.planned_cycles)
    cycles = [t * 1e6 for i, t in enumerate(diagnostics.cycle_times) if i not in planned]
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
    simulated: list[float] = []
    failed = 0
    fit_rows: list[tuple[float, float, float]] = []
    fit_walls: list[float] = []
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
            attempts = [e for e in result.events if e["type"] in ("replan", "reconnect")]
            for (kind, ok, wall), event in zip(
                result.context.diagnostics.planning, attempts, strict=True
            ):
                latencies[kind].append(wall * 1e3)  # failed attempts included
                failed += not ok
                fit_rows.append((1.0, event["validity_checks"], event["gridpoints"]))
                fit_walls.append(wall)
            simulated += [
                e["latency"] * 1e3 for e in result.events if e["type"] in ("replan", "reconnect")
            ]
    for kind, values in latencies.items():
        out[f"{kind}_wall_latency_ms_failures_included"] = {
            "p50": float(np.percentile(values, 50)) if values else None,
            "p95": float(np.percentile(values, 95)) if values else None,
            "count": len(values),
            "goal_p95": 8.0,
        }
    out["online_attempts_failed"] = failed
    out["latency_model_fit"] = _fit_latency_model(fit_rows, fit_walls)
    out["simulated_planning_latency_ms"] = {
        "p50": float(np.percentile(simulated, 50)) if simulated else None,
        "p95": float(np.percentile(simulated, 95)) if simulated else None,
        "count": len(simulated),
        "model": "setup 0.2 ms + 7.5 µs per validity check + 100 µs per gridpoint (run/latency.py)",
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


def _tcp_path(robot, joints_deg) -> np.ndarray:
    return np.array(
        [
            robot.tool_pose(np.radians(np.asarray(q[:6], dtype=float))).translation
            for q in joints_deg
        ]
    )


def bench_edo() -> dict[str, object]:
    """send-edo: stream rate and path deviation; paci run --backend edo: the closed loop."""
    import tempfile

    sys.path.insert(0, str(ROOT))
    from paci_cli.api import compile_task, read_plan, robot_for_plan, send_to_edo
    from paci_cli.edo.emulator import Emulator

    folder = Path(tempfile.mkdtemp())
    plan_file = folder / "a.plan.json"
    compile_task(EXAMPLE, plan_file)
    plan = read_plan(plan_file)
    robot = robot_for_plan(plan, str(plan_file))
    emulator = Emulator(keep_trace=True)
    port = emulator.start()
    timeline: list[tuple[str, float]] = []
    try:
        began = time.perf_counter()
        sent = send_to_edo(plan_file, "127.0.0.1", port, segments="1..5", timeline=timeline)
        wall = time.perf_counter() - began
    finally:
        emulator.stop()
    planned = np.vstack([np.degrees(np.asarray(s.trajectory.q)) for s in plan.segments[:5]])
    reference = _tcp_path(robot, planned)
    driven = _tcp_path(robot, [q for _, q in emulator.trace[::5]])
    deviation = [float(np.min(np.linalg.norm(reference - p, axis=1))) * 1e3 for p in driven]
    gaps = [
        (t_next - t) * 1e3
        for (kind, t), (next_kind, t_next) in itertools.pairwise(timeline)
        if kind == "ack" and next_kind == "publish"
    ]
    nominal = sum(s.nominal_duration for s in plan.segments[:5])
    send = {
        "moves": len(emulator.moves),
        "steps": sent,
        "wall_s_segments_1_5": wall,
        "nominal_s_segments_1_5": nominal,
        "path_deviation_mm_max": max(deviation),
        "path_deviation_mm_median": statistics.median(deviation),
        "ack_to_next_publish_ms_median": statistics.median(gaps) if gaps else None,
    }
    send["detour_deviation_mm_max"] = _bench_detour(folder, plan_file, robot)
    return {"send_edo": send, "closed_loop": _bench_closed_loop(folder, plan, robot)}


def _bench_detour(folder: Path, plan_file: Path, robot) -> float:
    """Case 3's detour (a simulated run) sent with send-edo: the TCP's distance from it [mm]."""
    import csv

    from paci_cli.api import run_plan_files, send_to_edo
    from paci_cli.edo.emulator import Emulator
    from paci_cli.run.loop import RunOptions

    run = folder / "case3"
    trace = ROOT / "examples" / "traces" / "case3.csv"
    run_plan_files(plan_file, trace, run, RunOptions(confirm_after=2.0))
    rows = [
        r for r in csv.DictReader((run / "telemetry.csv").open()) if r["segment"] == "transfer-A-C"
    ]
    joints = [[float(r[f"q{i}"]) for i in range(1, 7)] for r in rows]
    emulator = Emulator(keep_trace=True, joints=[float(np.degrees(v)) for v in joints[0]] + [28.0])
    port = emulator.start()
    try:
        send_to_edo(run, "127.0.0.1", port, plan_path=plan_file, segments="transfer-A-C")
    finally:
        emulator.stop()
    path = _tcp_path(robot, np.degrees(np.asarray(joints)))
    driven = _tcp_path(robot, [q for _, q in emulator.trace[::3]])
    return max(float(np.min(np.linalg.norm(path - p, axis=1))) for p in driven) * 1e3


def _bench_closed_loop(folder: Path, plan, robot) -> dict[str, object]:
    """Segment 5 of customization A (case 1) with --backend edo against the emulator."""
    import csv

    from paci_cli.api import run_plan_files, synthesize_trace
    from paci_cli.edo.emulator import Emulator
    from paci_cli.plan.io import write_plan
    from paci_cli.run.loop import RunOptions

    ids = [s.id for s in plan.segments]
    k = ids.index("transfer-A-C")
    segment = plan.segments[k].model_copy(update={"index": 0})
    home = list(segment.trajectory.q[0])
    cut = plan.model_copy(
        update={"segments": [segment], "robot": plan.robot.model_copy(update={"home": home})}
    )
    write_plan(cut, folder / "seg5.plan.json")
    synthesize_trace(folder / "seg5.plan.json", folder / "case1.csv")
    emulator = Emulator(joints=[float(np.degrees(v)) for v in home] + [80.0])
    port = emulator.start()
    try:
        began = time.perf_counter()
        result = run_plan_files(
            folder / "seg5.plan.json",
            folder / "case1.csv",
            folder / "run",
            RunOptions(),
            None,
            None,
            "edo",
            {"host": "127.0.0.1", "port": str(port)},
        )
        wall = time.perf_counter() - began
    finally:
        emulator.stop()
    rows = list(csv.DictReader((folder / "run" / "robot.csv").open()))
    cmd = np.array([[float(r[f"cmd_q{i}"]) for i in range(1, 7)] for r in rows])
    meas = np.array([[float(r[f"meas_q{i}"]) for i in range(1, 7)] for r in rows])
    error_deg = np.degrees(np.max(np.abs(cmd - meas), axis=1))
    tcp = [
        float(np.linalg.norm(robot.tool_pose(a).translation - robot.tool_pose(b).translation))
        for a, b in zip(cmd, meas, strict=True)
    ]
    times = np.array([float(r["wall_time"]) for r in rows])
    first_sent = next(i for i, r in enumerate(rows) if r["sent"] == "1")
    moved = next(i for i in range(first_sent, len(rows)) if np.any(meas[i] != meas[first_sent]))
    ages = [float(r["feedback_age"]) for r in rows]
    return {
        "status": result.status,
        "cycles": result.summary.cycles,
        "rate_hz_requested": 100.0,
        "rate_hz_achieved": result.summary.cycles / times[-1] if times[-1] > 0 else None,
        "wall_s": wall,
        "command_to_feedback_ms": (times[moved] - times[first_sent]) * 1e3,
        "feedback_age_ms_median": statistics.median(ages) * 1e3,
        "tracking_error_deg_max": float(np.max(error_deg)),
        "tracking_error_deg_median": float(np.median(error_deg)),
        "tracking_error_tcp_mm_max": max(tcp) * 1e3,
        "tracking_error_tcp_mm_median": statistics.median(tcp) * 1e3,
        "moves_streamed": len(emulator.moves),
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


ROBOT_TASKS = {
    "edo": EXAMPLE,
    "panda": ROOT / "examples" / "robots" / "panda.yaml",
    "ur5": ROOT / "examples" / "robots" / "ur5.yaml",
}


def bench_robot_geometry(name: str, collision: str = "convex") -> dict[str, object]:
    """Collision check and distance query per call for one robot in its example task's scene."""
    from paci_cli.kin.collision import CapsuleSet, CollisionWorld, DistanceQuery
    from paci_cli.kin.robot import load_robot
    from paci_cli.robots import builtin_description
    from paci_cli.spec.configurations import obstacle_shapes
    from paci_cli.spec.load import load_task

    description = builtin_description(name)
    if collision != description.collision:
        description = description.model_copy(update={"collision": collision})
    robot = load_robot(description)
    world = CollisionWorld(robot, obstacle_shapes(load_task(ROBOT_TASKS[name]).task.scene))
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
    return {
        "geometries": len(robot.geometries),
        "collision_pairs": len(world.geometry.collisionPairs),
        "collision_check_us": _per_call_us(lambda: world.in_collision(next_q()), 2000),
        "distance_to_2_capsules_us": _per_call_us(lambda: query.min_distance(next_q(), human), 500),
    }


def bench_robots() -> dict[str, object]:
    """Per shipped robot: collision and distance cost (convex hulls, and the raw meshes for the
    mesh robots), and the warm compile of its example task."""
    out: dict[str, object] = {}
    for name, task in ROBOT_TASKS.items():
        entry: dict[str, object] = {"convex": bench_robot_geometry(name)}
        if name != "edo":  # the e.DO is capsules and boxes: no meshes
            entry["mesh"] = bench_robot_geometry(name, "mesh")
        entry["warm_compile_ms"] = _warm_compile_ms(task)
        out[name] = entry
    return out


def _fit_latency_model(rows: list[tuple[float, float, float]], walls: list[float]) -> object:
    """Least-squares setup [ms], cost per check [µs] and per gridpoint [µs] of online attempts."""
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


def bench_limits(scenarios: int = 24) -> dict[str, object]:
    """Largest commanded acceleration / limit, from telemetry.csv finite differences.

    Seeded random obstructions of the moving segments of customization A (stops that begin
    while the path accelerates, resumes, detours) and e-stops (the fail-safe's stop), each run
    recorded and its joints differenced as a drive sees them.
    """
    import csv
    import tempfile

    from paci_cli.api import compile_task, robot_for_plan
    from paci_cli.backends.sim import SimBackend
    from paci_cli.human.sensor import EmulatedSensor, SensorOptions
    from paci_cli.human.synth import Obstruction, synthesize
    from paci_cli.human.trace import load_trace, write_trace
    from paci_cli.run.loop import RunOptions, run_plan
    from paci_cli.run.recorder import RunRecorder

    plan = compile_task(EXAMPLE)
    robot = robot_for_plan(plan, "plan")
    a_max = np.array(plan.robot.limits.acceleration)
    rng = np.random.default_rng(11)
    worst = 0.0
    statuses: dict[str, int] = {}
    with tempfile.TemporaryDirectory() as folder:
        tmp = Path(folder)
        for k in range(scenarios):
            segment = str(rng.choice(["approach-A", "transfer-A-C", "lift-A", "transfer-C-B"]))
            obstruction = Obstruction(
                segment,
                at=float(rng.uniform(0.1, 0.9)),
                start=float(rng.uniform(-0.5, 3.0)),
                duration=float(rng.uniform(0.3, 15.0)),
            )
            rows = synthesize(plan, robot, obstruction)
            if rng.uniform() < 0.3:
                rows = sorted(
                    [*rows, (float(rng.uniform(1, 25)), "", (), 0.0, "estop")],
                    key=lambda r: (r[0], r[4] != ""),
                )
            write_trace(tmp / "t.csv", rows)
            trace = load_trace(tmp / "t.csv")
            out = tmp / f"run{k}"
            result = run_plan(
                plan,
                robot,
                EmulatedSensor(trace, SensorOptions(seed=k)),
                trace.estops(),
                trace.confirms(),
                SimBackend(),
                RunOptions(confirm_after=2.0, seed=k),
                RunRecorder(out, robot.joint_names),
            )
            statuses[result.status] = statuses.get(result.status, 0) + 1
            with (out / "telemetry.csv").open() as f:
                table = list(csv.DictReader(f))
            if len(table) < 3:
                continue
            joints = [c for c in table[0] if c.startswith("q") and c[1:].isdigit()]
            q = np.array([[float(r[c]) for c in joints] for r in table])
            acc = np.diff(q, 2, axis=0) / 0.01**2
            worst = max(worst, float(np.max(np.abs(acc) / a_max)))
    return {
        "scenarios": scenarios,
        "statuses": statuses,
        "max_commanded_acceleration_over_limit": worst,
        "goal": "<= 1.0 (telemetry to 1e-9 rad: rounding adds at most 2e-5 rad/s²)",
    }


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
        "run": {**bench_run(args.repeats), "limits": bench_limits()},
        "sweep": bench_sweep(),
        "edo": bench_edo(),
        "hov": bench_hov(),
        "robots": bench_robots(),
    }
    from paci_cli.io import atomic_write_text

    atomic_write_text(args.out, json.dumps(results, indent=2) + "\n")
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
