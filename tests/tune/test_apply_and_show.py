"""What a study gives the user: show (front, trade-offs), report pages, a derived task."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from paci_cli.api import apply_tune_trial, tune_findings, tune_report
from paci_cli.cli.app import app
from paci_cli.errors import UserError
from paci_cli.spec.load import load_task
from paci_cli.sweep.executors import InProcess
from paci_cli.tune.analysis import TrialRow, best_tradeoffs, pareto_front
from paci_cli.tune.study import run_tune
from tests.conftest import EXAMPLES
from tests.tune.helpers import SEGMENT, options

TASK = EXAMPLES / "customization_a.yaml"


@pytest.fixture(scope="module")
def plan_file():
    from tests.run.helpers import example_plan_file

    return example_plan_file()


@pytest.fixture(scope="module")
def study_db(plan_file, tmp_path_factory):
    db = tmp_path_factory.mktemp("study") / "t.db"
    run_tune(plan_file, options(db, trials=4), InProcess())
    return db


def _row(number, time, separation, feasible=True, state="complete"):
    return TrialRow(number, state, {}, {}, (time, separation), feasible, "")


def test_the_front_holds_the_feasible_trials_nothing_dominates():
    rows = [
        _row(0, 10.0, 0.05),
        _row(1, 12.0, 0.10),
        _row(2, 12.0, 0.08),  # dominated by 1 (same time, less separation)
        _row(3, 20.0, 0.14),
        _row(4, 9.0, 0.20, feasible=False),  # would dominate all, but breaks a constraint
        _row(5, 8.0, 0.30, state="failed"),
    ]
    front = pareto_front(rows, ["time", "min_separation"])
    assert [r.number for r in front] == [0, 1, 3]
    best = best_tradeoffs(front, ["time", "min_separation"])
    assert best["time"].number == 0 and best["min_separation"].number == 3
    # scaled to [0, 1]: trial 1 is at (0.2, 0.444), nearer the ideal than 0 (0, 1) or 3 (1, 0)
    assert best["balanced"].number == 1


def test_show_prints_the_front_and_the_best_trade_offs(study_db):
    found = tune_findings(str(study_db))
    result = CliRunner().invoke(app, ["tune", "show", str(study_db)])
    assert result.exit_code == 0, result.output
    assert f"Pareto front: {len(found.front)} trials" in result.output
    assert f"balanced trade-off: trial {found.best['balanced'].number}" in result.output
    listed = CliRunner().invoke(app, ["tune", "show", str(study_db), "--json"])
    data = json.loads(listed.output)
    assert data["front"] == [r.number for r in found.front]
    assert [t["number"] for t in data["trials"]] == [0, 1, 2, 3]


def test_a_missing_study_is_a_located_error(study_db, tmp_path):
    result = CliRunner().invoke(app, ["tune", "show", str(tmp_path / "none.db")])
    assert result.exit_code == 1
    assert "--study: error[tune-study]" in result.output
    other = CliRunner().invoke(app, ["tune", "show", str(study_db), "--study-name", "x"])
    assert other.exit_code == 1 and "no study named 'x'" in other.output
    assert "studies there: tune" in other.output


def test_apply_writes_a_derived_task_with_the_trials_parameters(study_db, tmp_path):
    found = tune_findings(str(study_db))
    chosen = found.best["balanced"]
    out = tmp_path / "tuned.yaml"
    # the derived file extends the example by a relative path from its own folder
    written = apply_tune_trial(str(study_db), "tune", chosen.number, TASK, out)
    assert written == out
    loaded = load_task(out)
    assert loaded.task.name == f"customization-a-trial-{chosen.number}"
    segment = next(s for s in loaded.task.segments if s.id == SEGMENT)
    original = next(s for s in load_task(TASK).task.segments if s.id == SEGMENT)
    assert segment.behavior.kind == original.behavior.kind
    assert segment.behavior.inflation_radius == chosen.params["R"]
    assert segment.behavior.reaction_distance == chosen.params["R"] + chosen.params["d"]
    others = [s for s in loaded.task.segments if s.id != SEGMENT]
    assert others == [s for s in load_task(TASK).task.segments if s.id != SEGMENT]


def test_apply_refuses_a_trial_that_is_not_there_and_writes_nothing(study_db, tmp_path):
    out = tmp_path / "tuned.yaml"
    with pytest.raises(UserError, match="has no trial 9") as err:
        apply_tune_trial(str(study_db), "tune", 9, TASK, out)
    assert err.value.diagnostics[0].location().startswith("--trial")
    assert not out.exists()
    result = CliRunner().invoke(
        app, ["tune", "apply", str(study_db), str(TASK), "--trial", "9", "--as", str(out)]
    )
    assert result.exit_code == 1 and not out.exists()


def test_the_report_page_holds_optunas_figures_and_the_index_links_it(study_db, tmp_path):
    page = tune_report(str(study_db), "tune", tmp_path)
    text = page.read_text(encoding="utf-8")
    for title in ("Pareto front", "History: time", "Importances: min_separation"):
        assert f"<h2>{title}</h2>" in text
    assert text.count("Plotly.newPlot") == 5  # front, two histories, two importances
    assert (tmp_path / "plotly.min.js").stat().st_size > 1_000_000
    again = tune_report(str(study_db), "tune", tmp_path / "again")
    assert again.read_bytes() == page.read_bytes()  # the same study gives the same page
    result = CliRunner().invoke(
        app, ["report", "--study", str(study_db), "-o", str(tmp_path / "r")]
    )
    assert result.exit_code == 0, result.output
    index = (tmp_path / "r" / "index.html").read_text(encoding="utf-8")
    assert "<a href='tune_tune.html'>" in index


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["--space", "Rr=0.05:0.2"], "--space:2:1: error[tune-space]: --space 'Rr=0.05:0.2': "),
        (["--space", "R=0.2:0.05"], "--space:2:3: error[tune-space]: --space 'R=0.2:0.05': empty"),
        (
            ["--space", "R=0.05:0.2", "--constraint", "t>=S_p"],
            "--constraint:1:1: error[tune-space]: --constraint 't>=S_p': contradicts the space",
        ),
        (
            ["--space", "R=0.05:0.2", "--objective", "speed"],
            "--objective:1:1: error[tune-space]: --objective 'speed': unknown metric",
        ),
    ],
)
def test_bad_input_is_a_located_error_and_no_study_is_made(args, expected, plan_file, tmp_path):
    db = tmp_path / "t.db"
    command = ["tune", str(plan_file), "--segment", SEGMENT, "--space", "d=0.02:0.1"]
    result = CliRunner().invoke(app, [*command, *args, "--study", str(db)])
    assert result.exit_code == 1
    assert expected in result.output
    assert not db.exists()


def test_apply_writes_the_searched_horizon_and_the_studys_predictor(plan_file, tmp_path):
    from paci_cli.human.prediction.separation import PredictionOverride

    db = tmp_path / "h.db"
    prediction = PredictionOverride("constant_velocity", None)
    space = ("d=0.05,0.08", "R=0.1", "horizon=0:0.5")
    run_tune(plan_file, options(db, space=space, trials=1, batch=1, prediction=prediction))
    found = tune_findings(str(db))
    out = apply_tune_trial(str(db), "tune", 0, TASK, tmp_path / "h.yaml")
    behavior = next(s for s in load_task(out).task.segments if s.id == SEGMENT).behavior
    assert behavior.predictor == "constant_velocity"
    assert behavior.horizon == found.trials[0].params["horizon"]
