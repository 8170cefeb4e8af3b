from __future__ import annotations

import json
import subprocess
import sys

from typer.testing import CliRunner

from paci_cli.cli.app import app
from tests.conftest import CORPUS, EXAMPLES, ROOT

runner = CliRunner()
BAD = str(CORPUS / "invalid" / "unknown_planner.yaml")
GOOD = str(EXAMPLES / "customization_a.yaml")


def test_json_format_lists_every_diagnostic():
    result = runner.invoke(app, ["validate", "--format", "json", BAD, GOOD])
    assert result.exit_code == 1
    (diag,) = json.loads(result.stdout)["diagnostics"]
    assert diag["code"] == "unknown-planner"
    assert diag["hint"] == "did you mean 'RRTConnect'?"
    assert (diag["line"], diag["col"]) == (6, 90)


def test_github_format_is_a_workflow_annotation():
    result = runner.invoke(app, ["validate", "--format", "github", BAD])
    assert result.exit_code == 1
    assert result.stdout.startswith(f"::error file={BAD},line=6,col=90,title=unknown-planner::")


def test_clean_files_exit_zero_and_print_the_table():
    result = runner.invoke(app, ["validate", "--table", GOOD])
    assert result.exit_code == 0
    assert "transfer-A-C" in result.stdout and "limited_time_stop" in result.stdout


def test_missing_file_is_a_user_error():
    result = runner.invoke(app, ["validate", "no/such/task.yaml"])
    assert result.exit_code == 1
    assert "no/such/task.yaml: error[file-not-found]: no such file" in result.stdout


def test_usage_errors_exit_two():
    result = runner.invoke(app, ["validate", "--format", "xml", GOOD])
    assert result.exit_code == 2


def test_help_and_validate_do_not_import_ompl_or_toppra():
    code = (
        "import sys\n"
        "from paci_cli.cli.app import app\n"
        "try:\n"
        f"    app(['validate', {GOOD!r}])\n"
        "except SystemExit as e:\n"
        "    assert e.code == 0, e.code\n"
        "heavy = [m for m in ('ompl', 'toppra', 'matplotlib') if m in sys.modules]\n"
        "assert not heavy, heavy\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT, capture_output=True)
    code = (
        "import sys\nfrom paci_cli.cli.app import app\n"
        "try:\n    app(['--help'])\nexcept SystemExit:\n    pass\n"
        "heavy = [m for m in ('ompl', 'toppra', 'pinocchio', 'coal') if m in sys.modules]\n"
        "assert not heavy, heavy\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT, capture_output=True)
