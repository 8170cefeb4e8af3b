"""A predictor is one module of another package (entry point ``paci.predictors``): paci finds it."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

MODULE = '''
from typing import ClassVar

from paci_cli.human.prediction.base import Motion, still


class Frozen:
    """Frozen: the parts never move (a throwaway test predictor)."""

    kind: ClassVar[str] = "frozen"
    uncertain: ClassVar[bool] = False

    def __init__(self, noise):
        self._motion = None

    def observe(self, stamp, names, capsules):
        self._motion = still(stamp, names, capsules)

    def motion(self) -> Motion:
        return self._motion
'''

TASK = """version: 1
name: frozen-task
defaults: {predictor: frozen, horizon: 0.5}
segments:
  - id: wait
    plan: {technique: tool_operation, action: wait}
    behavior: {kind: human_contact, predictor: %s}
"""


def test_a_predictor_of_another_package_is_listed_and_accepted_by_task_files(tmp_path):
    root = tmp_path / "plugin"
    (root / "paci_frozen").mkdir(parents=True)
    (root / "paci_frozen" / "__init__.py").write_text(textwrap.dedent(MODULE))
    info = root / "paci_frozen-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: paci-frozen\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[paci.predictors]\nfrozen = paci_frozen:Frozen\n")
    env = {**os.environ, "PYTHONPATH": str(root)}

    def paci(*args):
        return subprocess.run(
            [sys.executable, "-m", "paci_cli", *args],
            env=env,
            capture_output=True,
            text=True,
            timeout=300,
        )

    kinds = json.loads(paci("kinds", "--json").stdout)
    assert {"family": "predictor", "kind": "frozen"}.items() <= next(
        k for k in kinds if k["kind"] == "frozen"
    ).items()
    good = tmp_path / "good.yaml"
    good.write_text(TASK % "frozen")
    checked = paci("validate", str(good))
    assert checked.returncode == 0, checked.stdout + checked.stderr
    bad = tmp_path / "bad.yaml"
    bad.write_text(TASK % "frozn")
    refused = paci("validate", str(bad))
    assert refused.returncode == 1
    assert "error[unknown-predictor]" in refused.stdout
    assert "did you mean 'frozen'?" in refused.stdout
