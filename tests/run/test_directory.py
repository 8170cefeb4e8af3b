"""Run directories are read back checked: located errors, and nothing edited is trusted."""

from __future__ import annotations

import json

import pytest

from paci_cli.api import read_plan, run_plan_files
from paci_cli.errors import UserError
from paci_cli.results.directory import check_against_plan, read_run_directory
from paci_cli.run.loop import RunOptions
from tests.run.helpers import example_plan_file


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs") / "case1"
    run_plan_files(example_plan_file(), None, out, RunOptions(confirm_after=0.5, max_time=12.0))
    return out


def copy(run_dir, tmp_path):
    target = tmp_path / "run"
    target.mkdir()
    for name in ("summary.json", "events.jsonl", "telemetry.csv", "sensed.csv"):
        (target / name).write_bytes((run_dir / name).read_bytes())
    return target


def test_a_run_reads_back_as_written(run_dir):
    run = read_run_directory(run_dir)
    plan = read_plan(example_plan_file())
    check_against_plan(run, plan)
    assert run.summary.plan.sha256 == plan.content_sha256
    assert len(run.telemetry["time"]) == run.summary.cycles
    assert run.events[-1].type == "run_end"


def test_an_edited_joint_is_refused_at_its_line(run_dir, tmp_path):
    target = copy(run_dir, tmp_path)
    lines = (target / "telemetry.csv").read_text().splitlines()
    header = lines[0].split(",")
    row = lines[200].split(",")
    q1 = header.index("q1")
    row[q1] = f"{float(row[q1]) + 0.5:.9f}"
    lines[200] = ",".join(row)
    (target / "telemetry.csv").write_text("\n".join(lines) + "\n")
    with pytest.raises(UserError) as err:
        check_against_plan(read_run_directory(target), read_plan(example_plan_file()))
    d = err.value.diagnostics[0]
    assert d.file.endswith("telemetry.csv") and d.line in (200, 201, 202)
    assert "q1 jumps" in d.message


def test_a_run_of_another_plan_or_a_damaged_summary_is_refused(run_dir, tmp_path):
    target = copy(run_dir, tmp_path)
    summary = json.loads((target / "summary.json").read_text())
    summary["plan"]["sha256"] = "0" * 64
    (target / "summary.json").write_text(json.dumps(summary))
    with pytest.raises(UserError, match="another plan"):
        check_against_plan(read_run_directory(target), read_plan(example_plan_file()))
    del summary["segments"]
    (target / "summary.json").write_text(json.dumps(summary))
    with pytest.raises(UserError) as err:
        read_run_directory(target)
    assert err.value.diagnostics[0].code == "run-dir"
    assert "segments" in err.value.diagnostics[0].message


def test_telemetry_of_another_run_is_refused(run_dir, tmp_path):
    target = copy(run_dir, tmp_path)
    text = (target / "telemetry.csv").read_text().replace("approach-A", "elsewhere", 1)
    (target / "telemetry.csv").write_text(text)
    with pytest.raises(UserError, match=r"not in summary\.json"):
        read_run_directory(target)
