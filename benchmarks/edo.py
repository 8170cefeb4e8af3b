"""e.DO figures against the emulator on 127.0.0.1: ``send-edo`` streaming and the closed loop.

Wall-clock figures of real sockets (the emulator runs in this process's threads); kept from
earlier issues under the same names.
"""

from __future__ import annotations

import itertools
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from benchmarks.measure import ROOT, TASK_A

EXAMPLE = TASK_A


def _tcp_path(robot, joints_deg) -> np.ndarray:
    return np.array(
        [
            robot.tool_pose(np.radians(np.asarray(q[:6], dtype=float))).translation
            for q in joints_deg
        ]
    )


def bench_edo() -> dict[str, object]:
    """send-edo: stream rate and path deviation; paci run --backend edo: the closed loop."""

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
