"""The committed example traces are what `make traces` writes from customization A."""

from __future__ import annotations

import pytest

from paci_cli.human.synth import Obstruction, synthesize
from paci_cli.human.trace import write_trace
from tests.conftest import EXAMPLES
from tests.run.helpers import example_plan

CASES = {
    "case1.csv": None,
    "case2.csv": Obstruction("transfer-A-C", at=0.5, start=0.5, duration=2.5),
    "case3.csv": Obstruction("transfer-A-C", at=0.5, start=0.5, duration=15.0),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_example_trace_is_current(name, tmp_path):
    plan, robot = example_plan()
    write_trace(tmp_path / name, synthesize(plan, robot, CASES[name]))
    committed = (EXAMPLES / "traces" / name).read_text()
    assert committed == (tmp_path / name).read_text(), "run: make traces"
