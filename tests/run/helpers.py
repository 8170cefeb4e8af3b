from __future__ import annotations

import functools

import numpy as np

from paci_cli.backends.sim import SimBackend
from paci_cli.human.sensor import EmulatedSensor, SensorOptions
from paci_cli.human.synth import synthesize
from paci_cli.human.trace import load_trace, write_trace
from paci_cli.run.loop import RunOptions, run_plan


class RecordingBackend(SimBackend):
    """A sim backend that keeps every command (q, qd)."""

    def __init__(self):
        super().__init__()
        self.log: list[tuple[np.ndarray, np.ndarray]] = []

    def write_command(self, q, qd):
        super().write_command(q, qd)
        self.log.append((np.array(q, dtype=float), np.array(qd, dtype=float)))


def run_case(
    plan, robot, tmp_path, obstruction=None, options=None, sensor=None, name="t.csv", extra_rows=()
):
    rows = synthesize(plan, robot, obstruction)
    rows = sorted([*rows, *extra_rows], key=lambda r: (r[0], r[4] != ""))
    write_trace(tmp_path / name, rows)
    trace = load_trace(tmp_path / name)
    backend = RecordingBackend()
    result = run_plan(
        plan,
        robot,
        EmulatedSensor(trace, sensor or SensorOptions()),
        trace.estops(),
        trace.confirms(),
        backend,
        options or RunOptions(confirm_after=2.0),
    )
    return result, backend


@functools.cache
def example_plan_file():
    """Customization A compiled once per test process; the plan file (read it, never change it)."""
    import tempfile
    from pathlib import Path

    from paci_cli.api import compile_task
    from tests.conftest import EXAMPLES

    out = Path(tempfile.mkdtemp()) / "a.plan.json"
    compile_task(EXAMPLES / "customization_a.yaml", out)
    return out


@functools.cache
def example_plan():
    """The plan of :func:`example_plan_file` and its robot (no fixture: hypothesis reprs stay short)."""
    from paci_cli.api import read_plan, robot_for_plan

    out = example_plan_file()
    plan = read_plan(out)
    return plan, robot_for_plan(plan, str(out))


def segments(result):
    """The run's segment summaries as summary.json has them (dicts)."""
    return result.summary.model_dump(mode="json", by_alias=True)["segments"]


def segment(result, segment_id):
    return next(s for s in segments(result) if s["id"] == segment_id)
