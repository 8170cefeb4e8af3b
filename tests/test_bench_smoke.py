"""The benchmarks keep working: quick runs of a few figures, and the measuring helpers.

No timing is asserted: only that figures are produced, named, counted and judged against
their goals consistently.
"""

from __future__ import annotations

import json
import sys

import pytest

from benchmarks import measure
from benchmarks.measure import Goal, Samples
from benchmarks.run import main


def test_interleaved_rotates_the_order_and_counts_failures():
    order: list[str] = []

    def case(name: str, fail: bool = False):
        def run(samples: Samples) -> None:
            order.append(name)

            def work() -> None:
                if fail:
                    raise ValueError("broken")

            measure.timed(work, samples)

        return run

    runs = measure.interleaved({"a": case("a"), "b": case("b", fail=True)}, 3, warmup=1)
    assert order == ["a", "b", "a", "b", "b", "a", "a", "b"]  # warm-up, then rotated rounds
    assert len(runs["a"].wall) == len(runs["a"].cpu) == 3
    assert runs["a"].failures == 0
    assert runs["b"].failures == 3 and runs["b"].wall == []
    assert runs["b"].errors[0] == "ValueError: broken"
    assert runs["b"].summary()["wall"]["median"] is None


def test_a_failing_command_is_counted_not_timed():
    samples = Samples()
    assert measure.command([sys.executable, "-c", "pass"], samples)
    assert not measure.command([sys.executable, "-c", "raise SystemExit(3)"], samples)
    assert samples.failures == 1 and len(samples.wall) == 1
    assert samples.errors[0].startswith("exit 3")


def test_linear_fit_and_paired_ratio():
    fit = measure.linear_fit([19, 38, 57, 76], [10.0 + 2.0 * n for n in (19, 38, 57, 76)])
    assert fit["slope"] == pytest.approx(2.0)
    assert fit["intercept"] == pytest.approx(10.0)
    assert fit["r2"] == pytest.approx(1.0)
    noisy = measure.linear_fit([1, 2, 3, 4], [1.0, 3.0, 2.0, 4.0])
    assert 0.0 < noisy["r2"] < 1.0
    top, bottom = Samples(cpu=[2.0, 3.0, 4.0]), Samples(cpu=[1.0, 1.0, 2.0])
    assert measure.paired_ratio(top, bottom)["median"] == pytest.approx(2.0)


@pytest.mark.parametrize(
    ("goal", "value", "met"),
    [
        (Goal("<=", 60.0), 59.0, True),
        (Goal("<=", 60.0), 61.0, False),
        (Goal(">=", 1000.0), 1200.0, True),
        (Goal(">=", 1000.0), 400.0, False),
        (Goal("<=", 8.0), None, None),
    ],
)
def test_goal_met(goal, value, met):
    assert goal.met(value) is met
    assert measure.figure("x", "ms", value, "cpu median", goal)["met"] is met


def test_unknown_group_is_an_error_with_a_hint(capsys):
    assert main(["--only", "compil"]) == 1
    err = capsys.readouterr().err
    assert "error[bench-group]: no benchmark group compil" in err
    assert "hint: the groups are cli, " in err


@pytest.mark.slow
def test_quick_run_writes_every_figure_with_its_goal(tmp_path):
    out = tmp_path / "results.json"
    assert main(["--quick", "--only", "slope,case3", "--out", str(out)]) == 0
    results = json.loads(out.read_text())
    assert results["settings"]["failed_groups"] == []
    slope = results["compile"]["per_segment"]
    assert slope["segments"] == [19, 38, 57, 76]
    assert slope["goal"] == "<= 2.5" and slope["unit"] == "ms/segment"
    assert slope["met"] is (slope["value"] <= 2.5)
    assert 0.0 <= slope["r2"] <= 1.0
    case3 = results["run"]["case3_simulated_over_time"]
    assert case3["status"] == "completed" and case3["failures"] == 0
    assert case3["repeats"] == 2 and case3["cpu"]["count"] == 2
    cycles = results["run"]["cycle_outside_replans"]
    assert cycles["runs"] == 2 and cycles["cycles"] > 0
    names = [row["figure"] for row in results["summary"]]
    assert names == [
        "compile.per_segment",
        "run.case3_simulated_over_time",
        "run.cycle_outside_replans",
    ]
    assert all(row["goal"] is not None for row in results["summary"])


@pytest.mark.slow
def test_the_blocked_task_and_the_baseline_both_run_ompl():
    from benchmarks.baseline import Baseline
    from benchmarks.measure import TASK_BLOCKED
    from paci_cli.api import compile_task

    plan = compile_task(TASK_BLOCKED)
    planned = [s.id for s in plan.segments if s.stats.planner is not None]
    assert planned == ["transfer-A-C"]
    baseline = Baseline(TASK_BLOCKED, plan)
    motions = [s for s in plan.segments if s.kind == "motion"]
    assert [m.id for m in baseline.motions] == [s.id for s in motions]
    assert baseline.run() > 0
    assert baseline.planned == ["transfer-A-C"]


def test_the_campaign_runs_make_sweep_papers_commands_elsewhere(tmp_path):
    from benchmarks.commands import _in_folder, sweep_paper_commands

    recipe = sweep_paper_commands()  # what `make -n sweep-paper` prints
    assert [words[1] for words in recipe] == ["compile", "sweep"]
    sweep = recipe[1]
    assert sweep[sweep.index("--repeats") + 1] == "20"
    moved = _in_folder(sweep, tmp_path, dask=2, quick=False)
    assert moved[0] == measure.paci()
    assert str(tmp_path / "sweep-paper") in moved
    assert not any(w.startswith("out/") for w in moved)
    assert moved[-2:] == ["--dask-local", "2"]
    assert moved[:-2][1:] == [
        str(tmp_path / w[4:]) if w.startswith("out/") else w for w in sweep[1:]
    ]
    quick = _in_folder(sweep, tmp_path, dask=None, quick=True)
    assert quick[quick.index("--repeats") + 1] == "1"
    assert "--dask-local" not in quick
    compile_ = _in_folder(recipe[0], tmp_path, dask=2, quick=True)
    assert "--dask-local" not in compile_  # only the sweep runs on the cluster


def test_a_partial_run_never_replaces_the_committed_results(capsys):
    from benchmarks.measure import ROOT

    committed = ROOT / "benchmarks" / "results.json"
    before = committed.read_bytes()
    assert main(["--quick", "--only", "cli", "--out", str(committed)]) == 1
    assert "error[bench-partial]" in capsys.readouterr().err
    assert committed.read_bytes() == before
