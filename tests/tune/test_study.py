"""Tuning studies: the sweep's executions, resumable, deterministic on every executor."""

from __future__ import annotations

import csv
import math
from collections import defaultdict

import pytest

from paci_cli.errors import UserError
from paci_cli.sweep.execution import execute, failed_outcome
from paci_cli.sweep.executors import DaskCluster, InProcess, ProcessPool
from paci_cli.sweep.study import SweepOptions, run_study
from paci_cli.tune.analysis import findings
from paci_cli.tune.objectives import metrics_of
from paci_cli.tune.study import run_tune
from tests.tune.helpers import FOREARM, SEGMENT, front, hypervolume, options, trials_of


@pytest.fixture(scope="module")
def plan_file():
    from tests.run.helpers import example_plan_file

    return example_plan_file()


def test_a_trial_is_the_sweeps_executions_and_its_metrics(plan_file, tmp_path):
    result = run_tune(plan_file, options(tmp_path / "t.db", trials=2), InProcess())
    assert result.ran == 2 and result.finished == 2
    for trial in result.study.trials:
        rows = trial.user_attrs["paci_rows"]
        assert [r["repeat"] for r in rows] == [0, 1]
        assert {r["point"] for r in rows} == {trial.number}
        metrics = trial.user_attrs["paci_metrics"]
        completed = [r["execution_time"] for r in rows if r["status"] == "completed"]
        assert metrics["time"] == pytest.approx(sum(completed) / len(completed))
        assert metrics["min_separation"] == min(r["min_separation"] for r in rows)
        assert trial.values == [metrics["time"], metrics["min_separation"]]
        t = trial.params["R"] + trial.params["d"]
        assert metrics["margin"] == pytest.approx(t - result.s_p, abs=1e-6)
    # execution k of every trial has the same seed: trials differ by their parameters only
    seeds = [[r["seed"] for r in t.user_attrs["paci_rows"]] for t in result.study.trials]
    assert seeds[0] == seeds[1] and seeds[0][0] != seeds[0][1]


def test_more_trials_extend_the_study_as_one_longer_command_would(plan_file, tmp_path):
    run_tune(plan_file, options(tmp_path / "a.db", trials=2), InProcess())
    again = run_tune(plan_file, options(tmp_path / "a.db", trials=4), InProcess())
    assert again.ran == 2
    whole = run_tune(plan_file, options(tmp_path / "b.db", trials=4), InProcess())
    assert trials_of(again.study) == trials_of(whole.study)
    done = run_tune(plan_file, options(tmp_path / "b.db", trials=4), InProcess())
    assert done.ran == 0 and trials_of(done.study) == trials_of(whole.study)


def test_a_study_made_with_other_settings_is_refused(plan_file, tmp_path):
    run_tune(plan_file, options(tmp_path / "t.db", trials=1, batch=1), InProcess())
    with pytest.raises(UserError, match=r"other settings \(repeats, seed differ\)") as err:
        run_tune(plan_file, options(tmp_path / "t.db", trials=1, batch=1, repeats=3, seed=4))
    assert err.value.diagnostics[0].code == "tune-study"


class BreakingTrialOne:
    """An executor whose executions of trial 1 break (as an internal error would)."""

    def run(self, jobs, on_row):
        for job in jobs:
            row = execute(job)
            if job.point == 1:
                head = {k: row[k] for k in ("point", "repeat", "seed", *job.values)}
                row = {**head, **failed_outcome("RuntimeError: the solver broke")}
            on_row(row)


def test_a_trial_whose_executions_fail_is_recorded_failed_with_its_reason(plan_file, tmp_path):
    result = run_tune(plan_file, options(tmp_path / "t.db", trials=3), BreakingTrialOne())
    states = [t.state.name for t in result.study.trials]
    assert states == ["COMPLETE", "FAIL", "COMPLETE"]
    reason = result.study.trials[1].user_attrs["paci_fail_reason"]
    assert reason == "2 of 2 executions failed; repeat 0: RuntimeError: the solver broke"
    found = findings(result.study)
    assert [r.number for r in found.trials if r.state == "failed"] == [1]
    assert 1 not in [r.number for r in found.front]
    assert result.finished == 3  # a failed trial counts: it is not run again


def test_a_constraint_keeps_breaking_trials_off_the_front(plan_file, tmp_path):
    study = run_tune(
        plan_file,
        options(tmp_path / "t.db", trials=4, constraints=("min_separation>=0.1",)),
        InProcess(),
    ).study
    found = findings(study)
    for row in found.trials:
        assert row.feasible == (row.metrics["min_separation"] >= 0.1)
    assert all(r.feasible for r in found.front)
    assert {r.number for r in found.front} <= {r.number for r in found.trials if r.feasible}


def _grid_points(folder) -> list[tuple[float, float]]:
    by_point = defaultdict(list)
    with (folder / "results.csv").open(encoding="utf-8") as handle:
        for row in csv.DictReader(handle):
            by_point[row["point"]].append(row)
    points = []
    for rows in by_point.values():
        m = metrics_of(rows, 0.0)
        points.append((m["time"], -m["min_separation"]))
    return points


@pytest.mark.slow
def test_a_study_finds_a_front_as_good_as_a_grid_of_the_same_budget(plan_file, tmp_path):
    """4 × 4 grid points × 3 repeats against 16 trials × 3 repeats (48 executions each)."""
    run_study(
        plan_file,
        tmp_path / "grid",
        SweepOptions(
            segments=(SEGMENT,),
            grid=("d=0.02:0.10:4", "R=0.05:0.25:4"),
            repeats=3,
            seed=0,
            obstruction=FOREARM,
        ),
        ProcessPool(2),
    )
    grid = _grid_points(tmp_path / "grid")
    study = run_tune(
        plan_file,
        options(tmp_path / "t.db", trials=16, repeats=3, batch=4, startup=6, seed=0),
        ProcessPool(2),
    ).study
    tuned = [(t.values[0], -t.values[1]) for t in study.trials if t.values]
    assert len(tuned) == 16
    everything = [p for p in grid + tuned if math.isfinite(p[0])]
    ref = (max(x for x, _ in everything) + 1.0, 0.0)  # the slowest time + 1 s, no separation
    assert front(grid) and front(tuned)
    assert hypervolume(tuned, ref) >= hypervolume(grid, ref)


@pytest.mark.slow
def test_the_same_seed_gives_the_same_trials_on_a_pool_and_on_dask(plan_file, tmp_path):
    pool = run_tune(plan_file, options(tmp_path / "pool.db"), ProcessPool(2)).study
    dask = run_tune(plan_file, options(tmp_path / "dask.db"), DaskCluster(local_workers=2)).study
    assert trials_of(pool) == trials_of(dask)
    rows = [[t.user_attrs["paci_rows"] for t in s.trials] for s in (pool, dask)]
    assert rows[0] == rows[1]


def test_a_trials_rows_are_the_rows_paci_sweep_gives_at_its_point(plan_file, tmp_path):
    """Execution k of a trial is the sweep's execution (point 0, repeat k) at its values."""
    study = run_tune(
        plan_file,
        options(tmp_path / "t.db", space=("d=0.05,0.08", "R=0.1,0.15"), trials=1, batch=1),
        InProcess(),
    ).study
    trial = study.trials[0]
    d, r = trial.params["d"], trial.params["R"]
    run_study(
        plan_file,
        tmp_path / "sweep",
        SweepOptions(
            segments=(SEGMENT,),
            grid=(f"d={d!r}", f"R={r!r}"),
            repeats=2,
            seed=3,
            obstruction=FOREARM,
        ),
        InProcess(),
    )
    with (tmp_path / "sweep" / "results.csv").open(encoding="utf-8") as handle:
        swept = list(csv.DictReader(handle))
    tuned = trial.user_attrs["paci_rows"]
    assert len(swept) == len(tuned) == 2
    for mine, theirs in zip(tuned, swept, strict=True):
        assert {k: str(v) for k, v in mine.items() if k != "point" and v is not None} == {
            k: v for k, v in theirs.items() if k != "point" and v != "nan"
        }


@pytest.mark.parametrize("sampler", ["nsga2", "random"])
def test_every_sampler_gives_the_same_trials_for_the_same_seed(plan_file, tmp_path, sampler):
    made = [
        run_tune(
            plan_file, options(tmp_path / f"{k}.db", sampler=sampler, population=2), InProcess()
        ).study
        for k in range(2)
    ]
    assert trials_of(made[0]) == trials_of(made[1])
    assert len({tuple(p.items()) for _, _, p, _ in trials_of(made[0])}) == 4  # 4 samples


def test_an_unknown_sampler_is_refused_before_a_study_is_made(plan_file, tmp_path):
    with pytest.raises(UserError, match="--sampler 'cmaes': one of tpe, nsga2, random"):
        run_tune(plan_file, options(tmp_path / "t.db", sampler="cmaes"))
    assert not (tmp_path / "t.db").exists()
