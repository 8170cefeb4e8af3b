"""Sweep grids: parsing, bounds before anything runs, and the values task files refuse."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.errors import UserError
from paci_cli.formats.distances import SafetyDistances
from paci_cli.sweep.grid import MAX_AXIS_VALUES, MAX_POINTS, Grid, distances_of, parse_axis

BASE = SafetyDistances(reaction=0.15, inflation=0.10, emergency=0.03, alert=0.30)


def test_grid_axes_parse_and_multiply():
    assert parse_axis("R=0.05:0.25:9").values[-1] == pytest.approx(0.25)
    assert len(parse_axis("R=0.05:0.25:9").values) == 9
    grid = Grid.parse(["d=0.02:0.10:5", "R=0.05:0.25:9"])
    points = grid.points()
    assert len(points) == 45 == grid.size and points[1] == {"d": 0.02, "R": 0.075}


@pytest.mark.parametrize(
    ("text", "message", "col"),
    [
        ("R", "expected NAME=START:STOP:N", 1),
        ("speed=1:2:3", "unknown parameter 'speed'", 1),
        ("R=0.1:x:3", "'x' is not a number", 7),
        ("R=0.1:0.2:2.5", "N must be a whole number", 11),
        ("R=0:0.2:3", "distances must be > 0 m, not 0", 3),
        ("t=0.1,-0.2", "distances must be > 0 m, not -0.2", 7),
        ("costs.replan.bias=1,2", "unknown parameter", 1),
        ("costs.replan.dist=0.1,-1", "the dist coefficient must be >= 0, not -1", 23),
        ("costs.stop_and_go.delay=-0.5", "the delay coefficient must be >= 0", 25),
        ("R=0.1:0.2:1:4", "expected START:STOP:N", 3),
        ("d=nan", "finite", 3),
    ],
)
def test_bad_grid_axes_are_refused_at_their_column(text, message, col):
    with pytest.raises(UserError) as err:
        parse_axis(text, 2)
    diagnostic = err.value.diagnostics[0]
    assert message in diagnostic.message and text in diagnostic.message
    assert (diagnostic.file, diagnostic.line, diagnostic.col) == ("--grid", 2, col)
    assert diagnostic.code == "sweep-grid"


def test_a_negative_base_coefficient_is_accepted_as_in_task_files():
    assert parse_axis("costs.replan.base=-1,2").values == (-1.0, 2.0)


def test_an_axis_with_ten_million_values_is_refused_without_building_it():
    with pytest.raises(UserError) as err:
        parse_axis("d=0.01:0.05:10000000", 1)
    message = err.value.diagnostics[0].message
    assert f"10000000 values; an axis has at most {MAX_AXIS_VALUES}" in message
    assert err.value.diagnostics[0].col == len("d=0.01:0.05:") + 1


def test_a_grid_of_a_million_points_is_refused_with_its_count_and_bound():
    with pytest.raises(UserError) as err:
        Grid.parse(["d=0.01:0.1:1000", "R=0.01:0.2:1000"])
    message = err.value.diagnostics[0].message
    assert f"1000 × 1000 = 1000000 points; a sweep has at most {MAX_POINTS}" in message
    assert err.value.diagnostics[0].line == 2


def test_d_r_and_t_together_and_a_repeated_name_are_refused():
    with pytest.raises(UserError, match="give two of d, R and t"):
        Grid.parse(["d=0.1", "R=0.1", "t=0.3"])
    with pytest.raises(UserError) as err:
        Grid.parse(["R=0.1", "R=0.2"])
    assert "already swept" in err.value.diagnostics[0].message
    assert err.value.diagnostics[0].line == 2


@pytest.mark.parametrize(
    ("point", "message"),
    [
        ({"t": 0.1, "R": 0.1}, "d = t - R = 0 m must be > 0"),
        ({"R": 0.2}, "d = t - R = -0.05 m must be > 0"),
        ({"emergency_distance": 0.2}, "emergency distance 0.2 m is not below t = 0.15 m"),
        ({"alert_distance": 0.1}, "alert distance 0.1 m is below t = 0.15 m"),
    ],
)
def test_points_a_task_file_would_refuse_are_refused(point, message):
    grid = Grid.parse([f"{k}={v}" for k, v in point.items()])
    with pytest.raises(UserError) as err:
        distances_of(point, BASE, grid)
    diagnostic = err.value.diagnostics[0]
    assert message in diagnostic.message and diagnostic.line == len(point)


def test_d_and_r_give_t_and_the_alert_follows_t():
    d = distances_of({"d": 0.3, "R": 0.1}, BASE)
    assert d == SafetyDistances(pytest.approx(0.4), 0.1, 0.03, pytest.approx(0.4))
    assert d.clearance == pytest.approx(0.3)
    assert distances_of({"d": 0.05, "t": 0.2}, BASE).inflation == pytest.approx(0.15)


@pytest.mark.parametrize(
    ("text", "message", "col"),
    [
        ("at=0.5,speed=fast", "speed='fast' is not a number", 14),
        ("at=0.5,sped=1", "unknown setting 'sped'", 8),
        ("at=0.5,at=0.6", "at is given twice", 8),
        ("at=2", "at=2 must be within 0..1", 1),
        ("speed=0", "speed=0 m/s must be > 0", 1),
    ],
)
def test_bad_obstruct_settings_are_located(text, message, col):
    from paci_cli.cli.sweep import _obstruction

    with pytest.raises(UserError) as err:
        _obstruction(text, "transfer-A-C")
    diagnostic = err.value.diagnostics[0]
    assert message in diagnostic.message and (diagnostic.file, diagnostic.col) == (
        "--obstruct",
        col,
    )


def test_an_approach_is_an_obstruct_setting():
    from paci_cli.cli.sweep import _obstruction

    obstruction = _obstruction("at=0.7,start=1,duration=15,speed=0.2,distance=0.3", "s")
    assert (obstruction.speed, obstruction.distance, obstruction.at) == (0.2, 0.3, 0.7)


def test_bad_sensor_settings_name_their_options():
    from paci_cli.human.sensor import sensor_options

    with pytest.raises(UserError) as err:
        sensor_options(float("nan"), -1.0, 0.0, 0.0, 0)
    assert [d.file for d in err.value.diagnostics] == [
        "--sensor-rate",
        "--sensor-noise",
        "--stale-after",
    ]
    assert "sensor noise -1.0 m must be >= 0" in err.value.diagnostics[1].message


def test_planning_latency_of_the_command_line():
    from paci_cli.cli.options import planning_latency as _latency

    assert _latency("model") is None and _latency("0.05") == 0.05
    with pytest.raises(UserError, match="expected 'model' or seconds >= 0"):
        _latency("-1")


_PIECES = "d R t costs.replan.dist alert_distance = : , 0.1 -2 1e9 nan inf 3 0 x 1000000 0.05 ."
_pieces = st.sampled_from([*_PIECES.split(), "", " ", "=="])


@settings(deadline=None, max_examples=300)
@given(st.lists(st.one_of(_pieces, st.text(max_size=4)), max_size=8).map("".join))
def test_any_grid_text_is_an_axis_or_a_located_error(text):
    try:
        axis = parse_axis(text, 1)
    except UserError as err:
        (diagnostic,) = err.diagnostics
        assert diagnostic.code == "sweep-grid" and (diagnostic.line, diagnostic.file) == (
            1,
            "--grid",
        )
        assert 1 <= diagnostic.col <= len(text) + 1
        return
    assert 1 <= len(axis.values) <= MAX_AXIS_VALUES
    assert all(v == v and abs(v) != float("inf") for v in axis.values)
