from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from paci_cli.api import file_schemas
from paci_cli.cli.app import app
from tests.conftest import ROOT

runner = CliRunner()


@pytest.mark.parametrize("name", sorted(file_schemas()))
def test_committed_schemas_are_current(name):
    committed = json.loads((ROOT / "schemas" / name).read_text())
    assert committed == json.loads(json.dumps(file_schemas()[name])), "run: make schemas"


def test_schema_command_writes_the_schema(tmp_path):
    result = runner.invoke(app, ["schema", "-o", str(tmp_path)])
    assert result.exit_code == 0
    written = json.loads((tmp_path / "task.schema.json").read_text())
    assert written["title"] == "paci task file"
    assert set(written["required"]) == {"version", "name", "segments"}


PAPER_TABLE_1 = {
    "technique": {
        "user_defined",
        "human_occupancy_volumes",
        "relevant_trajectory",
        "tool_operation",
    },
    "behavior": {
        "limited_time_stop",
        "unlimited_time_stop",
        "robot_trajectory_non_restrictive",
        "robot_trajectory_restrictive",
        "human_contact",
    },
    "controller": {"stop_and_go", "replan", "reconnect", "alert", "allowed_contact", "fail_safe"},
    "backend": {"sim", "edo"},
}


def test_kinds_lists_the_papers_table_1_with_a_description_each():
    result = runner.invoke(app, ["kinds", "--json"])
    assert result.exit_code == 0
    kinds = json.loads(result.stdout)
    for family, names in PAPER_TABLE_1.items():
        assert names <= {k["kind"] for k in kinds if k["family"] == family}, family
    assert all(k["doc"] and k["doc"] != "(no description)" for k in kinds)
    assert len(kinds) == len({(k["family"], k["kind"]) for k in kinds})  # no kind twice


def test_every_diagnostic_code_is_documented():
    from paci_cli.errors import CODES

    text = (ROOT / "docs" / "diagnostics.md").read_text()
    assert all(f"`{code}`" in text for code in CODES)
