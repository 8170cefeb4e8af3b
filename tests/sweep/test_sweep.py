"""Sweeps: every execution a row, resumable only into the same sweep, identical on every executor."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from paci_cli.api import run_sweep
from paci_cli.errors import UserError
from paci_cli.human.sensor import SensorOptions
from paci_cli.human.synth import Obstruction
from paci_cli.sweep.execution import STATUSES
from paci_cli.sweep.executors import InProcess
from paci_cli.sweep.results import read_rows
from paci_cli.sweep.study import SweepOptions
from tests.conftest import ROOT

SEGMENT = "transfer-A-C"
LONG = Obstruction(SEGMENT, at=0.5, start=0.5, duration=15.0)
GRID = ("d=0.05", "R=0.05,0.1")


def options(**changes):
    base = {
        "segments": (SEGMENT,),
        "grid": GRID,
        "repeats": 3,
        "seed": 5,
        "obstruction": LONG,
    }
    return SweepOptions(**{**base, **changes})


@pytest.fixture(scope="module")
def plan_file():
    from tests.run.helpers import example_plan_file

    return example_plan_file()


def _table(path):
    return [dict(row) for row in read_rows(path)]


@pytest.fixture(scope="module")
def reference(plan_file, tmp_path_factory):
    out = tmp_path_factory.mktemp("ref")
    result = run_sweep(plan_file, out, options(), InProcess())
    return out, result


def test_a_point_with_no_clearance_is_refused_before_running(plan_file, tmp_path):
    with pytest.raises(UserError) as err:
        run_sweep(plan_file, tmp_path, options(grid=("t=0.1", "R=0.1"), repeats=1))
    assert "d = t - R = 0 m must be > 0" in err.value.diagnostics[0].message
    assert not (tmp_path / "results.csv").exists()
    assert not (tmp_path / "manifest.json").exists()


def test_a_cost_override_for_a_controller_not_in_the_behaviour_is_refused(plan_file, tmp_path):
    with pytest.raises(UserError) as err:
        run_sweep(plan_file, tmp_path, options(grid=("costs.alert.base=1,2",), repeats=1))
    diagnostic = err.value.diagnostics[0]
    assert "no swept segment's behaviour uses controller 'alert'" in diagnostic.message
    assert (diagnostic.file, diagnostic.line) == ("--grid", 1)


def test_too_many_executions_are_refused_before_running(plan_file, tmp_path):
    with pytest.raises(UserError) as err:
        run_sweep(
            plan_file, tmp_path, options(grid=("d=0.01:0.1:1000", "R=0.05:0.1:10"), repeats=25)
        )
    assert "10000 grid points × 25 repeats = 250000 executions" in str(err.value)
    assert not (tmp_path / "results.csv").exists()


def test_results_and_summary_hold_every_execution(reference):
    out, result = reference
    rows = _table(out / "results.csv")
    assert [(int(r["point"]), int(r["repeat"])) for r in rows] == [
        (p, k) for p in range(2) for k in range(3)
    ]
    assert all(r["status"] in STATUSES for r in rows)
    for point in result.summary:
        mine = [r for r in rows if int(r["point"]) == point["point"]]
        done = [float(r["execution_time"]) for r in mine if r["status"] == "completed"]
        assert point["executions"] == 3 == point["completed"] + point["failsafe"] + point["other"]
        assert point["completed"] == len(done) and point["stats_over"] == "completed"
        if done:
            assert point["mean_time"] == pytest.approx(sum(done) / len(done), abs=1e-4)
            assert 0 < min(done) <= point["ci95_low"] <= point["ci95_high"] <= max(done)
        assert point["few"] is (len(done) < 5)
        assert point["t_minus_s_p"] == pytest.approx(point["t"] - point["s_p"], abs=2e-4)
    with (out / "summary.csv").open() as handle:
        header = next(csv.reader(handle))
    assert {"completed", "failsafe", "other", "ci_method", "few", "sp_human_speed"} <= set(header)
    sp = result.separation
    assert sp.reaction_time == pytest.approx(1 / 5 + 0 + 1 / 100)
    assert sp.human == pytest.approx(1.6 * (sp.reaction_time + sp.stopping_time))


def test_the_plot_is_a_real_picture(reference):
    out, result = reference
    png = out / "execution_time.png"
    assert png in result.files and (out / "execution_time.svg").read_text().startswith("<?xml")
    from matplotlib.image import imread

    pixels = imread(png)
    assert pixels.shape[0] > 300 and pixels.shape[1] > 500
    assert pixels.std() > 0.05  # not blank


def test_resuming_a_finished_sweep_runs_nothing_and_keeps_the_bytes(plan_file, reference, tmp_path):
    out, _ = reference
    before = (out / "results.csv").read_bytes(), (out / "summary.csv").read_bytes()
    result = run_sweep(plan_file, out, options(resume=True))
    assert (result.executed, result.skipped) == (0, 6)
    assert ((out / "results.csv").read_bytes(), (out / "summary.csv").read_bytes()) == before


@pytest.fixture(scope="module")
def small(plan_file, tmp_path_factory):
    out = tmp_path_factory.mktemp("small")
    run_sweep(plan_file, out, options(grid=("d=0.05", "R=0.05"), repeats=1))
    return out


@pytest.mark.parametrize(
    ("change", "key"),
    [
        ({"grid": ("d=0.05", "R=0.06")}, "grid"),
        ({"seed": 6}, "seed"),
        ({"repeats": 2}, "repeats"),
        ({"sensor": SensorOptions(latency=0.1)}, "sensor"),
        ({"obstruction": Obstruction(SEGMENT, at=0.4, duration=15.0)}, "human"),
        ({"segments": (SEGMENT, "descend-C")}, "segments"),
        ({"planning_budget": 500}, "planning"),
    ],
)
def test_resume_refuses_a_folder_of_another_sweep(plan_file, small, change, key):
    before = (small / "results.csv").read_bytes()
    settings = {"grid": ("d=0.05", "R=0.05"), "repeats": 1, "resume": True, **change}
    with pytest.raises(UserError) as err:
        run_sweep(plan_file, small, options(**settings))
    problems = [d for d in err.value.diagnostics if d.code == "sweep-resume"]
    assert [d for d in problems if f"made with {key} =" in d.message], err.value.diagnostics
    text = (small / "manifest.json").read_text().splitlines()
    assert all(f'"{d.message.split()[5]}":' in text[d.line - 1] for d in problems)
    assert (small / "results.csv").read_bytes() == before


def test_resume_refuses_another_plan_file(plan_file, small, tmp_path):
    other = tmp_path / "same-content-other-file.plan.json"
    other.write_text(json.dumps(json.loads(plan_file.read_text()), indent=1))
    with pytest.raises(UserError) as err:
        run_sweep(other, small, options(grid=("d=0.05", "R=0.05"), repeats=1, resume=True))
    assert "made with plan =" in err.value.diagnostics[0].message


def test_resume_refuses_results_without_a_manifest(plan_file, small, tmp_path):
    (tmp_path / "results.csv").write_bytes((small / "results.csv").read_bytes())
    with pytest.raises(UserError) as err:
        run_sweep(plan_file, tmp_path, options(grid=("d=0.05", "R=0.05"), repeats=1, resume=True))
    assert err.value.diagnostics[0].code == "sweep-resume"


def _damage(folder, line, column, value):
    path = folder / "results.csv"
    lines = path.read_text().splitlines()
    cells = lines[line - 1].split(",")
    header = lines[0].split(",")
    cells[header.index(column)] = value
    lines[line - 1] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")
    return 1 + sum(len(c) + 1 for c in cells[: header.index(column)])


@pytest.mark.parametrize(
    ("line", "column", "value", "message"),
    [
        (3, "seed", "12", "seed '12'; this sweep gives it"),
        (2, "execution_time", "fast", "execution_time = 'fast' is not a number"),
        (4, "status", "done", "unknown status 'done'"),
        (3, "R", "0.07", "point 0 of this sweep has R = 0.05"),
        (2, "point", "9", "point 9, repeat 0 is not part of this sweep"),
    ],
)
def test_a_damaged_results_file_is_a_located_error(
    plan_file, reference, tmp_path, line, column, value, message
):
    out, _ = reference
    for name in ("results.csv", "manifest.json"):
        (tmp_path / name).write_bytes((out / name).read_bytes())
    col = _damage(tmp_path, line, column, value)
    with pytest.raises(UserError) as err:
        run_sweep(plan_file, tmp_path, options(resume=True))
    (diagnostic,) = err.value.diagnostics
    assert diagnostic.code == "sweep-results" and message in diagnostic.message
    assert (diagnostic.file, diagnostic.line) == (str(tmp_path / "results.csv"), line)
    assert diagnostic.col == (1 if column == "point" else col)


def _cli(plan_file, out, *extra):
    return [
        sys.executable,
        "-m",
        "paci_cli",
        "sweep",
        str(plan_file),
        "--segment",
        SEGMENT,
        "--obstruct",
        "at=0.5,start=0.5,duration=15",
        *(x for g in GRID for x in ("--grid", g)),
        "--repeats",
        "3",
        "--seed",
        "5",
        "--workers",
        "1",
        "--out",
        str(out),
        *extra,
    ]


@pytest.mark.slow
def test_the_cli_reports_bad_grids_and_damaged_results_as_user_errors(
    plan_file, reference, tmp_path
):
    command = _cli(plan_file, tmp_path)
    command[command.index("d=0.05")] = "d=0.01:0.05:10000000"
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert done.returncode == 1
    assert "--grid:1:13: error[sweep-grid]: --grid 'd=0.01:0.05:10000000': 10000000 values" in (
        done.stderr
    )
    out, _ = reference
    for name in ("results.csv", "manifest.json"):
        (tmp_path / name).write_bytes((out / name).read_bytes())
    (tmp_path / "results.csv").write_text(
        (tmp_path / "results.csv").read_text().replace(",completed,", ",compl,", 1)
    )
    done = subprocess.run(
        _cli(plan_file, tmp_path, "--resume"), cwd=ROOT, capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 1, done.stderr
    assert (
        f"{tmp_path / 'results.csv'}:2:" in done.stderr and "unknown status 'compl'" in done.stderr
    )


@pytest.mark.slow
def test_sweep_takes_the_sensor_options_of_run(plan_file, tmp_path):
    done = subprocess.run(
        [
            *_cli(plan_file, tmp_path, "--sensor-latency", "0.1", "--stale-after", "5"),
            "--planning-budget",
            "700",
            "--planning-latency",
            "0",
            "--repeats",
            "1",
            "--sensor-rate",
            "10",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert (manifest["planning"]["budget"], manifest["planning"]["latency"]) == (700, 0.0)
    sensor = manifest["sensor"]
    assert sensor == {"rate": 10.0, "noise": 0.01, "latency": 0.1, "stale_after": 5.0}
    with (tmp_path / "summary.csv").open() as handle:
        first = next(csv.DictReader(handle))
    assert float(first["sp_reaction_time"]) == pytest.approx(1 / 10 + 0.1 + 1 / 100)
    assert "T_r 0.210" in done.stdout and "6 executions run" not in done.stdout


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGKILL])
def test_an_interrupted_sweep_resumes_to_the_same_table(plan_file, reference, tmp_path, sig):
    process = subprocess.Popen(
        _cli(plan_file, tmp_path), cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE
    )
    results = tmp_path / "results.csv"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and process.poll() is None:
        if results.exists() and len(results.read_text().splitlines()) >= 3:  # header + 2 rows
            break
        time.sleep(0.01)  # polling a file for a condition, not a fixed wait
    if process.poll() is None:
        os.kill(process.pid, sig)
    code = process.wait(timeout=60)
    kept = read_rows(results)
    assert 0 < len(kept) <= 6
    if code != 0:  # it was interrupted before the end
        assert code in (130, -signal.SIGKILL)
    done = subprocess.run(
        _cli(plan_file, tmp_path, "--resume"), cwd=ROOT, capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    out, _ = reference
    assert results.read_bytes() == (out / "results.csv").read_bytes()


def test_an_out_path_that_is_a_file_is_refused(plan_file, tmp_path):
    target = tmp_path / "results"
    target.write_text("not a folder")
    with pytest.raises(UserError, match="is a file, not a folder"):
        run_sweep(plan_file, target, options(repeats=1))
    assert target.read_text() == "not a folder"


def test_the_sweep_package_never_imports_the_api():
    import ast
    import pathlib

    import paci_cli.sweep

    folder = pathlib.Path(paci_cli.sweep.__file__).parent
    for module in folder.glob("*.py"):
        tree = ast.parse(module.read_text())
        imported = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
        assert "paci_cli.api" not in imported, module.name


@pytest.mark.slow
def test_a_trace_file_is_matched_by_its_bytes_on_resume(plan_file, tmp_path):
    from tests.conftest import EXAMPLES

    trace = tmp_path / "human.csv"
    trace.write_bytes((EXAMPLES / "traces" / "case1.csv").read_bytes())
    settings = {"grid": ("d=0.05", "R=0.05"), "repeats": 1, "obstruction": None, "human": trace}
    result = run_sweep(plan_file, tmp_path / "out", options(**settings))
    assert result.summary[0]["completed"] == 1
    with pytest.raises(UserError, match="give --human or --obstruct"):
        run_sweep(plan_file, tmp_path / "both", options(**{**settings, "obstruction": LONG}))
    trace.write_text(trace.read_text() + "400.0,,,,,,,,,estop\n")
    with pytest.raises(UserError) as err:
        run_sweep(plan_file, tmp_path / "out", options(**settings, resume=True))
    assert "made with human =" in err.value.diagnostics[0].message


def test_rows_count_the_time_inside_the_alert_distance(reference):
    # the forearm lies across the path for 15 s: the alarm is on for part of every execution,
    # and never longer than the execution itself
    out, _ = reference
    rows = _table(out / "results.csv")
    for row in rows:
        alerted = float(row["alert_time"])
        assert 0 < alerted <= float(row["execution_time"]) + 1e-9


def test_the_alert_clock_counts_cycles_inside_the_segments_alert_distance():
    from types import SimpleNamespace

    from paci_cli.sweep.execution import AlertClock

    clock = AlertClock(0.01)
    segment = SimpleNamespace(distances=SimpleNamespace(alert=0.3))
    for distance in (0.5, 0.3, 0.2, float("inf"), 0.29):
        clock(0.0, segment, distance)
    assert clock.total == pytest.approx(0.03)
