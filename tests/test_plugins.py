"""A new controller and behaviour are one module of another package: paci finds them everywhere.

The throwaway package lives in a temporary folder with its own ``*.dist-info`` (entry points
``paci.controllers`` and ``paci.behaviors``), put on the path of a fresh ``paci`` process:
nothing in paci changes, yet ``kinds``, the task schema, validation, compile, run and the
telemetry columns know the new kinds.
"""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
import textwrap

import pytest

MODULE = '''
from typing import ClassVar, Literal

from paci_cli.behaviors.base import BehaviorSpec, Cost
from paci_cli.controllers.base import Controller, Situation


class SlowDown(Controller):
    """Slow down: stop within twice the reaction distance (a throwaway test controller)."""

    kind: ClassVar[str] = "slow_down"

    def update(self, situation: Situation) -> float:
        self.blocked = situation.distance <= 2 * self.segment.distances.reaction
        return 0.0 if self.blocked else 1.0


class Careful(BehaviorSpec):
    """Careful: slow down early, else stop and go."""

    kind: Literal["careful"]
    controllers: ClassVar[tuple[str, ...]] = ("slow_down", "stop_and_go")
    default_costs: ClassVar[dict[str, Cost]] = {
        "slow_down": Cost(0.0, 0.0, 0.0),
        "stop_and_go": Cost(1.0, 0.0, 0.0),
    }
'''

ENTRY_POINTS = """
[paci.controllers]
slow_down = paci_throwaway.careful:SlowDown

[paci.behaviors]
careful = paci_throwaway.careful:Careful
"""

TASK = """version: 1
name: careful-task
segments:
  - id: reach
    plan: {technique: user_defined, goal: {joints: [0.5, 0.6, 0.8, 0, 0.9, 0]}}
    behavior: careful
"""


@pytest.fixture(scope="module")
def plugin_env(tmp_path_factory):
    root = tmp_path_factory.mktemp("plugin")
    package = root / "paci_throwaway"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "careful.py").write_text(textwrap.dedent(MODULE))
    info = root / "paci_throwaway-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: paci-throwaway\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(ENTRY_POINTS)
    env = {**os.environ, "PYTHONPATH": str(root)}
    return root, env


def paci(env, *args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "paci_cli", *args],
        env=env,
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_kinds_and_the_schema_list_the_new_kinds(plugin_env, tmp_path):
    _, env = plugin_env
    kinds = json.loads(paci(env, "kinds", "--json").stdout)
    found = {(k["family"], k["kind"]) for k in kinds}
    assert {("controller", "slow_down"), ("behavior", "careful")} <= found
    assert paci(env, "schema", "-o", str(tmp_path)).returncode == 0
    schema = (tmp_path / "task.schema.json").read_text()
    assert '"careful"' in schema


def test_a_task_with_the_new_behaviour_validates_compiles_runs_and_records_its_cost(
    plugin_env, tmp_path
):
    _, env = plugin_env
    task = tmp_path / "careful.yaml"
    task.write_text(TASK)
    checked = paci(env, "validate", str(task))
    assert checked.returncode == 0, checked.stdout + checked.stderr
    plan = tmp_path / "careful.plan.json"
    compiled = paci(env, "compile", str(task), "-o", str(plan), "--quiet")
    assert compiled.returncode == 0, compiled.stdout + compiled.stderr
    trace = tmp_path / "t.csv"
    assert paci(env, "trace", str(plan), "-o", str(trace)).returncode == 0
    out = tmp_path / "run"
    ran = paci(env, "run", str(plan), "--human", str(trace), "--out", str(out), "--quiet")
    assert ran.returncode == 0, ran.stdout + ran.stderr
    with (out / "telemetry.csv").open() as f:
        header = next(csv.reader(f))
    assert "cost_slow_down" in header
    summary = json.loads((out / "summary.json").read_text())
    assert summary["segments"][0]["behavior"] == "careful"


def test_without_the_package_the_kind_is_unknown(tmp_path):
    task = tmp_path / "careful.yaml"
    task.write_text(TASK)
    checked = paci(dict(os.environ), "validate", str(task))
    assert checked.returncode == 1
    assert "careful" in checked.stdout
