"""Human occupancy volumes: files, building from traces, and the planning technique."""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

from paci_cli.cli.app import app
from paci_cli.compile.pipeline import CompileOptions, compile_loaded
from paci_cli.human.occupancy import VolumeFileError, load_volumes
from paci_cli.human.occupancy_build import build_grid
from paci_cli.human.trace import load_trace
from paci_cli.spec.load import load_task
from paci_cli.techniques.occupancy_candidates import interference
from tests.conftest import EXAMPLES, write

TASK = """version: 1
name: hov
units: {{angles: deg}}
scene:
  obstacles:
    - {{name: table, kind: box, size: [1.2, 1.0, 0.04], pose: {{xyz: [0.25, 0, -0.02]}}}}
segments:
  - id: to-left
    plan: {{technique: user_defined, goal: {{joints: [-45, 55, 60, 0, 65, 0]}}}}
    behavior: limited_time_stop
  - id: across
    plan: {{technique: {technique}, goal: {{joints: [45, 55, 60, 0, 65, 0]}}{volumes}}}
    behavior: {{kind: limited_time_stop, reaction_distance: 0.05, inflation_radius: 0.03}}
"""
BOX = """version: 1
kind: boxes
thresholds: [0.5]
boxes:
  - {{min: [{x0}, -0.06, 0.0], max: [{x1}, 0.06, 0.5], probability: {p}, dwell: 6.0}}
"""


def _across(tmp_path, p, x0=0.33, x1=0.47, technique="human_occupancy_volumes"):
    write(tmp_path, "volumes.yaml", BOX.format(p=p, x0=x0, x1=x1))
    volumes = ", volumes: volumes.yaml" if technique == "human_occupancy_volumes" else ""
    task = write(tmp_path, "task.yaml", TASK.format(technique=technique, volumes=volumes))
    return compile_loaded(load_task(task), CompileOptions(seed=3)).segments[1]


def test_a_certain_volume_on_the_straight_path_is_avoided(tmp_path):
    across = _across(tmp_path, 0.95)
    chosen = next(c for c in across.candidates if c.chosen)
    assert chosen.threshold == 0.5 and chosen.interference == 0.0
    ignore = next(c for c in across.candidates if c.threshold is None)
    assert ignore.interference == pytest.approx(0.95) and chosen.expected < ignore.expected


def test_an_unlikely_volume_is_ignored(tmp_path):
    across = _across(tmp_path, 0.01)
    straight = _across(tmp_path / "ud", 0.01, technique="user_defined")
    assert across.trajectory == straight.trajectory
    chosen = next(c for c in across.candidates if c.chosen)
    assert chosen.interference == pytest.approx(0.01)


def test_no_volume_on_the_path_gives_the_user_defined_path(tmp_path):
    across = _across(tmp_path, 0.9, x0=-0.8, x1=-0.7)
    straight = _across(tmp_path / "ud", 0.9, technique="user_defined")
    assert across.trajectory == straight.trajectory
    assert all(c.interference == 0.0 for c in across.candidates)


def test_candidates_are_deterministic_for_a_seed(tmp_path):
    a = _across(tmp_path, 0.95)
    b = _across(tmp_path, 0.95)
    assert a.candidates == b.candidates and a.trajectory == b.trajectory


@pytest.mark.parametrize("seed", range(20))
def test_the_interference_estimate_lies_within_its_bounds(seed):
    p = np.random.default_rng(seed).uniform(0, 1, seed % 7)
    estimate, low, high = interference(p)
    assert low - 1e-12 <= estimate <= high + 1e-12


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("version: 1\nkind: boxes\nthresholds: [1.5]\nboxes: []\n", "must be <= 1"),
        ("version: 1\nkind: blobs\nthresholds: [0.5]\n", "unknown"),
        (
            "version: 1\nkind: voxels\nvoxel: 0.04\norigin: [0, 0, 0]\nthresholds: [0.5]\nvoxels: [[1, 2, 3, 1.4, 0]]\n",
            "outside [0, 1]",
        ),
        (
            "version: 1\nkind: boxes\nthresholds: [0.5]\nboxes:\n  - {min: [0, 0, 0], max: [0, 1, 1], probability: 0.5}\n",
            "max must exceed min",
        ),
        (
            "version: 1\nkind: boxes\nthresholds: [0.5]\nboxes:\n  - {min: [5, 0, 0], max: [6, 1, 1], probability: 0.5}\n",
            "outside its workspace",
        ),
        (
            "version: 1\nkind: boxes\nthresholds: [0.5]\nthresholds: [0.2]\nboxes: []\n",
            "duplicate key",
        ),
    ],
)
def test_bad_volume_files_give_located_errors(tmp_path, text, message):
    path = write(tmp_path, "v.yaml", text)
    with pytest.raises(VolumeFileError) as err:
        load_volumes(path, "v.yaml")
    first = err.value.diagnostics[0]
    assert message in first.message and first.file == "v.yaml" and first.line >= 1


def test_the_grid_counts_the_time_the_forearm_spends_in_each_voxel():
    trace = load_trace(EXAMPLES / "traces" / "case3.csv")
    grid = build_grid([trace], 0.04, [0.1, 0.5], exclude=("torso",))
    voxels = np.array(grid["voxels"])
    assert len(voxels) > 10
    assert np.all((voxels[:, 3] > 0) & (voxels[:, 3] <= 1))
    # the forearm rests near the operator most of the time, reaches across for 15 s of ~57 s
    assert voxels[:, 3].max() > 0.6 and voxels[:, 3].min() < 0.4
    assert voxels[:, 4].max() >= 15.0


def test_hov_build_and_show_commands(tmp_path):
    runner = CliRunner()
    out = tmp_path / "v.yaml"
    result = runner.invoke(
        app,
        [
            "hov",
            "build",
            str(EXAMPLES / "traces" / "case2.csv"),
            "-o",
            str(out),
            "--exclude",
            "torso",
        ],
    )
    assert result.exit_code == 0, result.output
    shown = runner.invoke(app, ["hov", "show", str(out)])
    assert shown.exit_code == 0 and "HOV p >= 0.1" in shown.stdout
    assert load_volumes(out).count > 0


def test_hov_check_compares_every_candidate_with_simulation(tmp_path):
    from paci_cli.api import check_hov, compile_task

    plan = tmp_path / "hov.plan.json"
    compile_task(EXAMPLES / "hov" / "task.yaml", plan)
    held_out = [EXAMPLES / "hov" / f"trace{k:02d}.csv" for k in (10, 11)]
    rows = check_hov(plan, "transfer-A-C", held_out)
    assert rows and sum(r["chosen"] for r in rows) == 1 and sum(r["best"] for r in rows) == 1
    for r in (r for r in rows if "simulated" in r):
        assert r["simulated"] >= r["nominal"] - 0.05
        assert r["error"] == pytest.approx(
            abs(r["predicted"] - r["simulated"]) / r["simulated"], abs=1e-3
        )
        # the breakdown adds up: nominal + stops + the rest is the simulated time
        parts = r["nominal"] + r["simulated_stops"] + r["simulated_detours"]
        assert parts == pytest.approx(r["simulated"], abs=1e-3)
        assert r["simulated_low"] <= r["simulated"] <= r["simulated_high"]


def test_a_window_counts_only_that_part_of_the_traces():
    trace = load_trace(EXAMPLES / "traces" / "case3.csv")
    whole = build_grid([trace], 0.04, [0.5], exclude=("torso",))
    during = build_grid([trace], 0.04, [0.5], exclude=("torso",), window=(9.0, 20.0))
    p_whole = {tuple(v[:3]): v[3] for v in whole["voxels"]}
    p_during = {tuple(v[:3]): v[3] for v in during["voxels"]}
    crossing = max(p_during, key=lambda k: p_during[k] if p_whole.get(k, 1) < 0.5 else -1)
    assert p_during[crossing] > p_whole[crossing]
