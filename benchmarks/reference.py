"""Reference figures kept from earlier issues: per-call costs, robots, limits, determinism, HOV.

Per-call costs are the median of 5 batches of wall time in this process (microbenchmarks of
one library call each, not of a command); the others are counts and ratios, not times.
"""

from __future__ import annotations

import contextlib
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from benchmarks.measure import ROOT, TASK_A, Goal, figure

EXAMPLE = TASK_A


def _per_call_us(func: Callable[[], object], calls: int) -> float:
    samples = []
    for _ in range(5):
        start = time.perf_counter()
        for _ in range(calls):
            func()
        samples.append((time.perf_counter() - start) / calls * 1e6)
    return statistics.median(samples)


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


def bench_sweep(quick: bool = False) -> dict[str, object]:
    """90 executions of the paper's grid in a warm process: 1 vs 2 workers; idle vs loaded rows."""
    import tempfile

    from paci_cli.api import compile_task, run_sweep
    from paci_cli.human.synth import Obstruction
    from paci_cli.sweep.executors import InProcess, ProcessPool
    from paci_cli.sweep.study import SweepOptions

    tmp = Path(tempfile.mkdtemp())
    plan = tmp / "a.plan.json"
    compile_task(EXAMPLE, plan)
    approach = Obstruction("transfer-A-C", **PAPER_OBSTRUCTION)
    subset = ["d=0.02:0.10:5", "R=0.05:0.25:9"] if not quick else ["d=0.05", "R=0.10"]
    repeats = 2 if not quick else 1
    executions = (45 if not quick else 1) * repeats
    timings = {}
    for workers, executor in ((1, InProcess()), (2, ProcessPool(2))):
        began = time.perf_counter()
        run_sweep(
            plan,
            tmp / f"w{workers}",
            SweepOptions(
                segments=("transfer-A-C",),
                grid=tuple(subset),
                repeats=repeats,
                obstruction=approach,
            ),
            executor,
        )
        timings[workers] = time.perf_counter() - began
    return {
        f"speedup_2_over_1_workers_{executions}_executions": timings[1] / timings[2],
        f"wall_s_{executions}_executions_in_process": timings,
        f"idle_vs_two_busy_processes_{executions}_executions": _rows_idle_vs_loaded(
            plan, tmp / "load", tuple(subset), repeats
        ),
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
        "prediction_error_chosen": figure(
            "relative error of the chosen candidate's predicted expected time against the "
            "held-out traces 05..09 (`paci hov check`)",
            "",
            chosen["error"],
            "value",
            Goal("<=", 0.10),
        ),
        "chosen_was_best": chosen["best"],
        "candidates": rows,
        "chosen_candidate_planning_ms": (
            segment.stats.planning_s + segment.stats.shortening_s + segment.stats.retiming_s
        )
        * 1e3,
    }


def _warm_compile_ms(task: Path) -> float:
    """CPU time [ms] of the compile of a loaded task, median of 5 after one warm-up."""
    from paci_cli.compile.pipeline import compile_loaded
    from paci_cli.spec.load import load_task

    loaded = load_task(task)
    compile_loaded(loaded)
    times = []
    for _ in range(5):
        began = time.process_time()
        compile_loaded(loaded)
        times.append((time.process_time() - began) * 1e3)
    return statistics.median(times)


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
        entry["warm_loaded_compile_cpu_ms_median_of_5"] = _warm_compile_ms(task)
        out[name] = entry
    return out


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
        "max_commanded_acceleration_over_limit": figure(
            "largest |commanded acceleration| / limit over seeded obstructed and e-stopped runs "
            "of A, from telemetry.csv second differences (telemetry to 1e-9 rad: rounding adds "
            "at most 2e-5 rad/s²)",
            "ratio",
            worst,
            "max",
            Goal("<=", 1.0),
        ),
    }
