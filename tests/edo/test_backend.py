"""``paci run --backend edo`` against the emulated e.DO, and the backend contract."""

from __future__ import annotations

import csv
import json
import math
import threading

import pytest
from typer.testing import CliRunner

from paci_cli.backends import BACKENDS, create_backend
from paci_cli.backends.base import BackendContext, RobotBackend
from paci_cli.cli.app import app
from paci_cli.edo import protocol as p
from paci_cli.errors import BackendError
from paci_cli.human.synth import Obstruction, synthesize
from paci_cli.human.trace import write_trace
from tests.edo.conftest import segment_plan_file

runner = CliRunner()
SEG5 = "transfer-A-C"


def _start_deg(plan_file):
    from paci_cli.api import read_plan

    plan = read_plan(plan_file)
    return [math.degrees(v) for v in plan.robot.home] + [80.0]


def _trace(plan_file, tmp_path, obstruction=None):
    from paci_cli.api import read_plan, robot_for_plan

    plan = read_plan(plan_file)
    rows = synthesize(plan, robot_for_plan(plan, "plan"), obstruction)
    write_trace(tmp_path / "trace.csv", rows)
    return tmp_path / "trace.csv"


def _run(plan_file, trace, out, port, *extra, quiet=True):
    args = ["run", str(plan_file), "--human", str(trace), "--out", str(out)]
    args += ["--quiet"] if quiet else []
    args += ["--backend", "edo", "--host", "127.0.0.1", "--port", str(port), "--confirm-after", "2"]
    return runner.invoke(app, [*args, *extra])


def test_case_3_on_the_emulated_edo_stops_switches_and_goes_around(emulator, tmp_path):
    plan_file = segment_plan_file(SEG5)
    trace = _trace(plan_file, tmp_path, Obstruction(SEG5, at=0.5, start=0.5, duration=15.0))
    em = emulator(joints=_start_deg(plan_file))
    result = _run(plan_file, trace, tmp_path / "run", em.port)
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    seg = summary["segments"][0]
    assert summary["status"] == "completed"
    assert seg["stops"] >= 1
    assert seg["switches"][0]["from"] == "stop_and_go"
    assert seg["switches"][0]["to"] in ("reconnect", "replan")
    assert seg["reconnects"] + seg["replans"] >= 1
    # the simulator's run directory, plus the commanded and measured joints
    for name in ("summary.json", "events.jsonl", "telemetry.csv", "sensed.csv", "robot.csv"):
        assert (tmp_path / "run" / name).is_file()
    rows = list(csv.DictReader((tmp_path / "run" / "robot.csv").open()))
    assert {f"meas_q{i}" for i in range(1, 7)} <= set(rows[0])
    assert sum(int(r["sent"]) for r in rows) == len(em.moves)
    assert em.problems == []
    # every streamed move is blended, then one stops at the goal, where the robot ends
    assert all(m["delay"] == p.FLY for m in em.moves[:-1]) and em.moves[-1]["delay"] == 0
    last = [float(rows[-1][f"meas_q{i}"]) for i in range(1, 7)]
    goal = [float(rows[-1][f"cmd_q{i}"]) for i in range(1, 7)]
    assert last == pytest.approx(goal, abs=math.radians(0.05))


def test_killing_the_robot_link_mid_run_fails_safe_with_exit_4(emulator, tmp_path):
    plan_file = segment_plan_file("approach-A")
    trace = _trace(plan_file, tmp_path)
    em = emulator(joints=_start_deg(plan_file))
    killer = threading.Thread(
        target=lambda: em.wait_until(lambda: len(em.moves) >= 5) and em.stop()
    )
    killer.start()
    result = _run(plan_file, trace, tmp_path / "run", em.port, quiet=False)
    killer.join()
    assert result.exit_code == 4, result.output
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["status"] == "failsafe"
    assert summary["reason"] == "robot fault: the connection to the robot was lost"
    assert "failsafe (robot fault: the connection to the robot was lost)" in result.output
    # the watchdog's beat stopped with the run (it would otherwise beat on forever)
    assert "paci-edo-heartbeat" not in [t.name for t in threading.enumerate()]


def test_brakes_applied_mid_run_fail_safe_and_cancel_nothing(emulator, tmp_path):
    plan_file = segment_plan_file("approach-A")
    em = emulator(joints=_start_deg(plan_file), brake_after=4)
    result = _run(plan_file, _trace(plan_file, tmp_path), tmp_path / "run", em.port)
    assert result.exit_code == 4, result.output
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["reason"].startswith("robot fault: the robot is BRAKED")
    assert len(em.moves) == 5  # nothing after the move that found the brakes on


def test_joint_feedback_that_stops_is_a_fault_and_the_queue_is_cancelled(emulator, tmp_path):
    plan_file = segment_plan_file("approach-A")
    em = emulator(joints=_start_deg(plan_file), mute_after=4)
    result = _run(plan_file, _trace(plan_file, tmp_path), tmp_path / "run", em.port)
    assert result.exit_code == 4, result.output
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["reason"].startswith("robot fault: no joint feedback for")
    moves = [f["msg"] for f in em.received if f.get("topic") == p.T_MOVE and "msg" in f]
    assert moves[-1]["move_command"] == p.CANCEL  # and nothing streamed after it


def test_an_uncalibrated_robot_is_refused_before_anything_is_written(emulator, tmp_path):
    plan_file = segment_plan_file("approach-A")
    em = emulator(state=p.NOT_CALIBRATED, opcode=p.JOINT_UNCALIBRATED)
    result = _run(plan_file, _trace(plan_file, tmp_path), tmp_path / "run", em.port)
    assert result.exit_code == 1
    assert "NOT_CALIBRATED" in result.output and "--init" in result.output
    assert not (tmp_path / "run").exists()
    assert em.moves == []


def test_a_robot_away_from_the_plan_start_is_refused(emulator, tmp_path):
    plan_file = segment_plan_file("approach-A")
    start = _start_deg(plan_file)
    start[1] += 5.0
    em = emulator(joints=start)
    result = _run(plan_file, _trace(plan_file, tmp_path), tmp_path / "run", em.port)
    assert result.exit_code == 1
    assert "not at the plan's start: joint_2" in result.output
    assert em.moves == []


def test_unknown_backends_and_options_get_a_did_you_mean(tmp_path):
    plan_file = segment_plan_file("approach-A")
    trace = _trace(plan_file, tmp_path)
    args = ["run", str(plan_file), "--human", str(trace), "--out", str(tmp_path / "r"), "-q"]
    result = runner.invoke(app, [*args, "--backend", "edoo"])
    assert result.exit_code == 1 and "did you mean 'edo'" in result.output
    result = runner.invoke(app, [*args, "--backend", "edo", "--host", "h", "-B", "windw=2"])
    assert result.exit_code == 1 and "did you mean 'window'" in result.output
    result = runner.invoke(app, [*args, "--backend", "edo"])
    assert result.exit_code == 1 and "--host" in result.output


def test_every_backend_satisfies_the_contract():
    context = BackendContext(("j1",), (-1.0,), (1.0,), (1.0,), (1.0,))
    assert {"sim", "edo"} <= set(BACKENDS.kinds())
    assert isinstance(create_backend("sim", {}, context), RobotBackend)
    assert isinstance(create_backend("edo", {"host": "127.0.0.1"}, context), RobotBackend)
    with pytest.raises(BackendError):
        create_backend("edo", {"host": "h", "period": "0"}, context)


def test_kinds_lists_the_backends_with_their_options():
    result = runner.invoke(app, ["kinds", "--json"])
    backends = {k["kind"]: k["doc"] for k in json.loads(result.stdout) if k["family"] == "backend"}
    assert set(backends) >= {"sim", "edo"}
    assert "host" in backends["edo"] and "tracking_limit" in backends["edo"]


def test_a_command_beyond_the_speed_limits_is_never_sent(emulator):
    import numpy as np

    em = emulator()
    limits = (math.radians(22.8),) * 3 + (math.radians(33.6),) * 3
    context = BackendContext(
        tuple(f"joint_{i}" for i in range(1, 7)), (-3.0,) * 6, (3.0,) * 6, limits, (1.0,) * 6
    )
    backend = create_backend("edo", {"host": "127.0.0.1", "port": str(em.port)}, context)
    q = np.zeros(6)
    backend.connect(q)
    backend.start(q)
    qd = np.array(limits) * 0.5
    backend.write_command(q + 0.01, qd)  # within the limits: streamed
    assert backend.fault() is None
    qd[2] = limits[2] * 1.01
    backend.write_command(q + 0.02, qd)
    assert backend.fault() == "commanded speed 23.0 deg/s on joint_3 beyond its limit"
    backend.write_command(q + 0.03, qd * 0)
    backend.close()
    assert em.wait_until(lambda: not em.sockets)
    assert [m["target"]["joints_data"][0] for m in em.moves] == [
        pytest.approx(math.degrees(0.01) + 0.25 * math.degrees(limits[0]) * 0.5, abs=1e-3)
    ]
