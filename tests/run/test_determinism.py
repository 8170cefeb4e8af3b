"""A run is a pure function of its inputs and seed: the same bytes idle and under load."""

from __future__ import annotations

import subprocess
import sys
from contextlib import contextmanager

from paci_cli.api import run_plan_files
from paci_cli.human.sensor import SensorOptions
from paci_cli.run.loop import RunOptions
from tests.conftest import EXAMPLES
from tests.run.helpers import example_plan_file

RUN_FILES = ("summary.json", "events.jsonl", "telemetry.csv", "sensed.csv")


@contextmanager
def busy_cores(n: int = 2):
    """``n`` processes burning a CPU core each, for the duration of the block."""
    burners = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(n)]
    try:
        yield
    finally:
        for p in burners:
            p.kill()
            p.wait()


def _run(out):
    result = run_plan_files(
        example_plan_file(),
        EXAMPLES / "traces" / "case3.csv",
        out,
        RunOptions(confirm_after=2.0, seed=3),
        SensorOptions(seed=3),
    )
    return result, {name: (out / name).read_bytes() for name in RUN_FILES}


def test_a_run_is_byte_identical_idle_and_under_load(tmp_path):
    idle, idle_files = _run(tmp_path / "idle")
    with busy_cores(2):
        _, loaded_files = _run(tmp_path / "loaded")
    assert any(e["type"] in ("replan", "reconnect") for e in idle.events), "case 3 plans online"
    for name in RUN_FILES:
        assert idle_files[name] == loaded_files[name], f"{name} differs under load"
