"""Sweeps: grids, resumable results, identical rows on every executor, the plot."""

from __future__ import annotations

import csv
import os
import signal
import subprocess
import sys
import time

import pytest

from paci_cli.api import run_sweep
from paci_cli.errors import UserError
from paci_cli.human.synth import Obstruction
from paci_cli.sweep.executors import DaskCluster, InProcess, ProcessPool
from paci_cli.sweep.grid import Grid, parse_axis
from paci_cli.sweep.results import read_rows
from tests.conftest import ROOT

SEGMENT = "transfer-A-C"
LONG = Obstruction(SEGMENT, at=0.5, start=0.5, duration=15.0)
GRID = ["d=0.05", "R=0.05,0.1"]


@pytest.fixture(scope="module")
def plan_file():
    from tests.run.helpers import example_plan_file

    return example_plan_file()


def _table(path):
    return [{k: v for k, v in row.items()} for row in read_rows(path)]


@pytest.fixture(scope="module")
def reference(plan_file, tmp_path_factory):
    out = tmp_path_factory.mktemp("ref")
    run_sweep(
        plan_file, [SEGMENT], GRID, out, repeats=3, seed=5, obstruction=LONG, executor=InProcess()
    )
    return _table(out / "results.csv")


def test_grid_axes_parse_and_multiply():
    assert parse_axis("R=0.05:0.25:9").values[-1] == pytest.approx(0.25)
    assert len(parse_axis("R=0.05:0.25:9").values) == 9
    grid = Grid([parse_axis("d=0.02:0.10:5"), parse_axis("R=0.05:0.25:9")])
    points = grid.points()
    assert len(points) == 45 and points[1] == {"d": 0.02, "R": 0.075}


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("R", "expected NAME=START:STOP:N"),
        ("speed=1:2:3", "unknown parameter 'speed'"),
        ("R=0.1:x:3", "values must be numbers"),
        ("R=0:0.2:3", "distances must be > 0"),
        ("costs.replan.bias=1,2", "unknown parameter"),
    ],
)
def test_bad_grid_axes_are_refused(text, message):
    with pytest.raises(UserError) as err:
        parse_axis(text)
    assert message in str(err.value.diagnostics[0].message)


def test_a_point_with_no_clearance_is_refused_before_running(plan_file, tmp_path):
    with pytest.raises(UserError) as err:
        run_sweep(plan_file, [SEGMENT], ["t=0.1", "R=0.1"], tmp_path, repeats=1, obstruction=LONG)
    assert "d = t - R = 0 m must be > 0" in err.value.diagnostics[0].message
    assert not (tmp_path / "results.csv").exists()


def test_a_cost_override_for_a_controller_not_in_the_behaviour_is_refused(plan_file, tmp_path):
    with pytest.raises(UserError) as err:
        run_sweep(
            plan_file, [SEGMENT], ["costs.alert.base=1,2"], tmp_path, repeats=1, obstruction=LONG
        )
    assert (
        "no swept segment's behaviour uses controller 'alert'" in err.value.diagnostics[0].message
    )


@pytest.mark.slow
def test_the_pool_and_dask_give_the_rows_of_one_process(plan_file, reference, tmp_path):
    run_sweep(
        plan_file,
        [SEGMENT],
        GRID,
        tmp_path / "pool",
        repeats=3,
        seed=5,
        obstruction=LONG,
        executor=ProcessPool(2),
    )
    assert _table(tmp_path / "pool" / "results.csv") == reference
    run_sweep(
        plan_file,
        [SEGMENT],
        GRID,
        tmp_path / "dask",
        repeats=3,
        seed=5,
        obstruction=LONG,
        executor=DaskCluster(local_workers=2),
    )
    assert _table(tmp_path / "dask" / "results.csv") == reference


def test_results_and_summary_hold_every_execution(plan_file, reference, tmp_path):
    result = run_sweep(plan_file, [SEGMENT], GRID, tmp_path, repeats=3, seed=5, obstruction=LONG)
    assert len(reference) == 6 and {r["status"] for r in reference} == {"completed"}
    assert [row["executions"] for row in result.summary] == [3, 3]
    with (tmp_path / "summary.csv").open() as handle:
        summary = list(csv.DictReader(handle))
    assert (
        float(summary[0]["ci95_low"])
        <= float(summary[0]["mean_time"])
        <= float(summary[0]["ci95_high"])
    )
    assert result.separation["s_p"] > result.separation["human"] > 0


def test_the_plot_is_a_real_picture(plan_file, tmp_path):
    result = run_sweep(plan_file, [SEGMENT], GRID, tmp_path, repeats=2, seed=1, obstruction=LONG)
    png = tmp_path / "execution_time.png"
    assert png in result.files and (tmp_path / "execution_time.svg").read_text().startswith("<?xml")
    from matplotlib.image import imread

    pixels = imread(png)
    assert pixels.shape[0] > 300 and pixels.shape[1] > 500
    assert pixels.std() > 0.05  # not blank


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
    assert _table(results) == reference
