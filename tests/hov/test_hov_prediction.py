"""Occupancy candidates that differ, their predicted execution, and the example's claims."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.compile.pipeline import CompileOptions, compile_loaded
from paci_cli.human.occupancy import Occupancy, VolumeFileError, load_volumes, parse_timeline
from paci_cli.human.occupancy_build import build_grid, write_grid
from paci_cli.human.trace import load_trace
from paci_cli.run.occupancy_check import interval
from paci_cli.spec.load import load_task
from paci_cli.techniques.occupancy_candidates import merged_boxes
from tests.conftest import EXAMPLES, write
from tests.hov.test_hov import TASK

BOXES = """version: 1
kind: boxes
thresholds: [0.5]
traces: 4
boxes:
  - {{min: [0.33, -0.06, 0.0], max: [0.47, 0.06, 0.5], probability: {p}, dwell: 6.0}}
episodes:
  - "{timeline}"
"""


def _across(tmp_path, p, timeline, name="t"):
    folder = tmp_path / name
    write(folder, "volumes.yaml", BOXES.format(p=p, timeline=timeline))
    task = write(
        folder,
        "task.yaml",
        TASK.format(technique="human_occupancy_volumes", volumes=", volumes: volumes.yaml"),
    )
    return compile_loaded(load_task(task), CompileOptions(seed=3)).segments[1]


def test_an_operator_who_never_comes_costs_nothing(tmp_path):
    # the box is certain by its probability, but the traces never saw anyone in it
    across = _across(tmp_path, 0.9, "")
    ignore = next(c for c in across.candidates if c.threshold is None)
    assert ignore.chosen and ignore.expected == ignore.duration and ignore.stops == 0.0


def test_a_habitual_stay_on_the_path_is_avoided_and_predicted_as_stops(tmp_path):
    # in every building trace the operator stands in the box from before the robot comes
    across = _across(tmp_path, 0.9, "0:0-12 1:0-12 2:0-12 3:0-12")
    ignore = next(c for c in across.candidates if c.threshold is None)
    chosen = next(c for c in across.candidates if c.chosen)
    assert chosen.threshold == 0.5 and chosen.stops == 0.0
    assert ignore.interference == 1.0 and ignore.stops + ignore.detours > 0
    assert ignore.detour_probability == 1.0  # the stay outlasts the limited time stop
    assert chosen.expected < ignore.expected


def test_longer_stays_never_predict_a_shorter_execution(tmp_path):
    expected = []
    for n, stay in enumerate((0.5, 1.5, 3.0, 6.0)):
        across = _across(tmp_path, 0.1, " ".join(f"{k}:0-{stay}" for k in range(4)), f"s{n}")
        expected.append(next(c for c in across.candidates if c.threshold is None).expected)
    assert expected == sorted(expected) and expected[-1] > expected[0]


def test_identical_candidates_are_reported_once(tmp_path):
    # the volume is off the path: every threshold gives the straight path
    folder = tmp_path / "off"
    text = BOXES.format(p=0.9, timeline="0:0-5").replace("[0.33, -0.06", "[-0.8, -0.06")
    write(folder, "volumes.yaml", text.replace("max: [0.47", "max: [-0.7"))
    task = write(
        folder,
        "task.yaml",
        TASK.format(technique="human_occupancy_volumes", volumes=", volumes: volumes.yaml"),
    )
    across = compile_loaded(load_task(task), CompileOptions(seed=3)).segments[1]
    twin = next(c for c in across.candidates if c.threshold == 0.5)
    assert not twin.distinct and twin.reason == "the same path as ignoring the volumes"
    assert (
        twin.trajectory is None and sum(c.distinct and c.feasible for c in across.candidates) == 1
    )


@pytest.mark.parametrize(
    ("timeline", "message"),
    [
        ("0:5-1", "START <= END"),
        ("x:0-1", "is not TRACE:START-END"),
        ("0:a-b", "is not START-END"),
    ],
)
def test_bad_timelines_give_located_errors(tmp_path, timeline, message):
    path = write(tmp_path, "v.yaml", BOXES.format(p=0.5, timeline=timeline))
    with pytest.raises(VolumeFileError) as err:
        load_volumes(path, "v.yaml")
    first = err.value.diagnostics[0]
    assert message in first.message and first.line == 8


def test_timelines_must_match_the_cells_and_traces(tmp_path):
    path = write(tmp_path, "v.yaml", BOXES.format(p=0.5, timeline="7:0-1"))
    with pytest.raises(VolumeFileError) as err:
        load_volumes(path, "v.yaml")
    assert "names trace 7, but traces: 4" in err.value.diagnostics[0].message
    text = BOXES.format(p=0.5, timeline="0:0-1") + '  - "1:0-1"\n'
    with pytest.raises(VolumeFileError) as err:
        load_volumes(write(tmp_path, "w.yaml", text), "w.yaml")
    assert "2 timelines for 1 cells" in err.value.diagnostics[0].message


def test_a_duplicate_key_is_still_refused_with_its_line(tmp_path):
    text = BOXES.format(p=0.5, timeline="0:0-1").replace("traces: 4\n", "traces: 4\ntraces: 5\n")
    with pytest.raises(VolumeFileError) as err:
        load_volumes(write(tmp_path, "v.yaml", text), "v.yaml")
    assert "duplicate key" in err.value.diagnostics[0].message


def test_built_timelines_round_trip(tmp_path):
    trace = load_trace(EXAMPLES / "traces" / "case3.csv")
    grid = build_grid([trace, trace], 0.04, [0.5], exclude=("torso",), window=(9.0, 20.0))
    write_grid(tmp_path / "v.yaml", grid)
    occupancy = load_volumes(tmp_path / "v.yaml")
    assert occupancy.traces == 2 and occupancy.horizon == pytest.approx(11.0)
    assert len(occupancy.episodes) and set(occupancy.episodes[:, 1]) == {0.0, 1.0}
    # a voxel's occupations cover at least the fraction of time its probability says
    for cell in range(occupancy.count):
        mine = occupancy.episodes[occupancy.episodes[:, 0] == cell]
        covered = float((mine[:, 3] - mine[:, 2]).sum()) / (2 * 11.0)
        assert covered >= occupancy.probability[cell] - 0.02


def test_parse_timeline():
    assert parse_timeline("0:0-1.5,2-3 4:1-2") == [(0, 0.0, 1.5), (0, 2.0, 3.0), (4, 1.0, 2.0)]
    assert parse_timeline("") == []


@settings(max_examples=60, deadline=None)
@given(st.sets(st.tuples(*[st.integers(0, 5)] * 3), min_size=1, max_size=60))
def test_merged_boxes_cover_exactly_the_voxels(voxels):
    keys = np.array(sorted(voxels), dtype=float)
    edge = 0.04
    lows = keys * edge
    occupancy = Occupancy(
        lows, lows + edge, np.full(len(keys), 0.5), np.zeros(len(keys)), [0.5], voxel=edge
    )
    boxes = merged_boxes(occupancy, np.arange(len(keys)))
    volume = sum(float(np.prod(hi - lo)) for lo, hi in boxes)
    assert volume == pytest.approx(len(keys) * edge**3)  # no overlap, nothing extra
    centres = lows + edge / 2
    inside = [sum(bool(np.all((c > lo) & (c < hi))) for lo, hi in boxes) for c in centres]
    assert inside == [1] * len(keys)  # each voxel in exactly one box
    assert len(boxes) <= len(keys)


def test_the_interval_is_seeded_and_holds_the_mean():
    values = [4.1, 7.9, 4.2, 9.5, 4.0, 6.6]
    assert interval(values, 3) == interval(values, 3)
    low, high = interval(values, 3)
    assert low <= float(np.mean(values)) <= high and low < high


def test_the_example_shows_the_benefit(tmp_path):
    """The done-when of issue 18 on examples/hov: held-out traces trace10..19."""
    from paci_cli.api import check_hov, compile_task

    plan = tmp_path / "hov.plan.json"
    compile_task(EXAMPLES / "hov" / "task.yaml", plan)
    held_out = [EXAMPLES / "hov" / f"trace{k:02d}.csv" for k in range(10, 20)]
    rows = check_hov(plan, "transfer-A-C", held_out)
    simulated = [r for r in rows if "simulated" in r]
    chosen = next(r for r in simulated if r["chosen"])
    ignore = next(r for r in simulated if r["threshold"] is None)
    assert len(simulated) >= 2 and all(s == "completed" for r in simulated for s in r["statuses"])
    assert chosen["best"] and chosen["error"] <= 0.10
    assert chosen["simulated"] < ignore["simulated"]
