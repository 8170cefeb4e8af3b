"""paci benchmarks: `make bench` runs them all and writes benchmarks/results.json.

Each figure is the median of repeated runs on this machine; the goals come from the issues.
Timings are measured here, never asserted in tests.
"""

from __future__ import annotations

import argparse
import contextlib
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
    }
    from paci_cli.io import atomic_write_text

    atomic_write_text(args.out, json.dumps(results, indent=2) + "\n")
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
