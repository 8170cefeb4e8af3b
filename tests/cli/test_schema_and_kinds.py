from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from paci_cli.api import file_schemas, list_kinds
from paci_cli.behaviors import BEHAVIORS
from paci_cli.cli.app import app
from paci_cli.controllers import CONTROLLERS
from paci_cli.techniques import TECHNIQUES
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


def test_kinds_lists_every_registered_kind():
    result = runner.invoke(app, ["kinds", "--json"])
    assert result.exit_code == 0
    listed = {(k["family"], k["kind"]) for k in json.loads(result.stdout)}
    for family, registry in (
        ("technique", TECHNIQUES),
        ("behavior", BEHAVIORS),
        ("controller", CONTROLLERS),
    ):
        assert {(family, k) for k in registry.kinds()} <= listed
    assert all(info.doc for info in list_kinds())


def test_every_diagnostic_code_is_documented():
    from paci_cli.errors import CODES

    text = (ROOT / "docs" / "diagnostics.md").read_text()
    assert all(f"`{code}`" in text for code in CODES)
