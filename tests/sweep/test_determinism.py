"""The issue-11 promise: a sweep's rows depend only on its inputs and seed.

The same small sweep gives byte-identical results.csv and summary.csv on one process, on a
forked pool while two other processes burn both cores, and on a Dask LocalCluster.
"""

from __future__ import annotations

import subprocess
import sys

import pytest

from paci_cli.api import run_sweep
from paci_cli.human.synth import Obstruction
from paci_cli.sweep.executors import DaskCluster, InProcess, ProcessPool
from paci_cli.sweep.study import SweepOptions

SEGMENT = "transfer-A-C"
OPTIONS = SweepOptions(
    segments=(SEGMENT,),
    grid=("d=0.02,0.05,0.1", "R=0.05,0.1,0.15"),
    repeats=2,
    seed=11,
    obstruction=Obstruction(SEGMENT, at=0.5, start=0.5, duration=15.0),
)


def _files(folder):
    return (folder / "results.csv").read_bytes(), (folder / "summary.csv").read_bytes()


class CpuBurners:
    """Two processes that spin until stopped (artificial load, ended by their own pids)."""

    def __enter__(self):
        code = "while True: pass"
        self.processes = [subprocess.Popen([sys.executable, "-c", code]) for _ in range(2)]
        return self

    def __exit__(self, *exc):
        for process in self.processes:
            process.kill()
            process.wait(timeout=30)


@pytest.mark.slow
def test_the_same_sweep_gives_the_same_bytes_on_any_executor_and_load(tmp_path):
    from tests.run.helpers import example_plan_file

    plan = example_plan_file()
    run_sweep(plan, tmp_path / "one", OPTIONS, InProcess())
    reference = _files(tmp_path / "one")
    assert reference[0].count(b"\n") == 1 + 9 * 2
    with CpuBurners():
        run_sweep(plan, tmp_path / "loaded", OPTIONS, ProcessPool(2))
    assert _files(tmp_path / "loaded") == reference
    run_sweep(plan, tmp_path / "dask", OPTIONS, DaskCluster(local_workers=2))
    assert _files(tmp_path / "dask") == reference
