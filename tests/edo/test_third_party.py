"""A backend from another package, found through the ``paci.backends`` entry-point group."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

from tests.edo.conftest import segment_plan_file

BACKEND = '''
"""A counting robot from a third-party package (it wraps paci's simulation)."""

import json
from pathlib import Path

from paci_cli.backends.sim import SimBackend


class CountingBackend(SimBackend):
    """Counts commands and writes them to a file when released."""

    OPTIONS = {"tally": "file to write the command count to"}

    def __init__(self, tally):
        super().__init__()
        self.tally = Path(tally)

    @classmethod
    def from_options(cls, options, context):
        if "tally" not in options:
            raise ValueError("give -B tally=FILE")
        return cls(options["tally"])

    def close(self):
        self.tally.write_text(json.dumps({"commands": self.commands, "width": self.width}))
'''


def _install(site):
    """A distribution on a path entry: its module and its dist-info with an entry point."""
    (site / "paci_counting_backend.py").write_text(textwrap.dedent(BACKEND))
    info = site / "paci_counting_backend-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(
        "Metadata-Version: 2.1\nName: paci-counting-backend\nVersion: 0.1\n"
    )
    (info / "entry_points.txt").write_text(
        "[paci.backends]\ncounting = paci_counting_backend:CountingBackend\n"
    )


def _paci(site, *args):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(site), os.getcwd()])}
    return subprocess.run(
        [sys.executable, "-c", "from paci_cli.cli.app import main; main()", *args],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )


def test_a_third_party_backend_runs_through_backend_without_changing_paci(tmp_path):
    site = tmp_path / "site"
    site.mkdir()
    _install(site)
    plan_file = segment_plan_file("descend-A", "grip-A")
    from paci_cli.api import synthesize_trace

    synthesize_trace(plan_file, tmp_path / "trace.csv")
    kinds = _paci(site, "kinds", "--json")
    assert kinds.returncode == 0, kinds.stderr
    listed = {k["kind"]: k["doc"] for k in json.loads(kinds.stdout) if k["family"] == "backend"}
    assert listed["counting"].startswith("Counts commands") and "tally" in listed["counting"]
    tally = tmp_path / "tally.json"
    args = [
        "run",
        str(plan_file),
        "--human",
        str(tmp_path / "trace.csv"),
        "-o",
        str(tmp_path / "r"),
    ]
    run = _paci(site, *args, "--backend", "counting", "-B", f"tally={tally}", "-q")
    assert run.returncode == 0, run.stderr
    counted = json.loads(tally.read_text())
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert counted["commands"] == summary["cycles"] > 0
    assert counted["width"] == 0.028  # grip-A closed the gripper through the backend
    missing = _paci(site, *args, "--backend", "counting", "-q")
    assert missing.returncode == 1 and "give -B tally=FILE" in missing.stderr + missing.stdout
