"""Tuning spaces, objectives and constraints: located errors before anything runs."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from paci_cli.errors import UserError
from paci_cli.formats.distances import SafetyDistances
from paci_cli.tune.objectives import parse_constraints, parse_objectives
from paci_cli.tune.space import Space, parse_parameter

CONTROLLERS = {"stop_and_go", "replan", "reconnect"}
BASE = SafetyDistances(0.15, 0.10, 0.02, 0.2)


def _where(err: pytest.ExceptionInfo[UserError]) -> tuple[str, int, int, str, str | None]:
    d = err.value.diagnostics[0]
    return d.location(), d.line, d.col, d.message, d.hint


def test_ranges_choices_log_and_the_short_cost_names():
    space = Space.parse(
        ["d=0.02:0.15", "R=0.03:0.3:log", "reconnect.base=1,3,6", "horizon=0:1.5"], CONTROLLERS
    )
    assert space.names == ["d", "R", "costs.reconnect.base", "horizon"]
    d, r, base, _ = space.parameters
    assert (d.low, d.high, d.log, d.choices) == (0.02, 0.15, False, None)
    assert r.log and r.distribution().log
    assert base.choices == (1.0, 3.0, 6.0)
    assert list(base.distribution().choices) == [1.0, 3.0, 6.0]


@pytest.mark.parametrize(
    ("text", "message", "col", "hint"),
    [
        ("Rr=0.05:0.2", "unknown parameter 'Rr'", 1, "did you mean R?"),
        ("reconect.base=1:3", "unknown parameter", 1, "costs.reconnect.base"),
        ("alarm.base=1:3", "unknown parameter 'alarm.base'", 1, None),
        ("R=0.2:0.05", "empty range: LOW 0.2 must be below HIGH 0.05", 3, None),
        ("R=0.1:0.1", "empty range", 3, None),
        ("R=0:0.2", "distances must be > 0 m", 3, None),
        ("R=0.1:x", "'x' is not a number", 7, None),
        ("R=0.01:1:lin", "expected LOW:HIGH or LOW:HIGH:log", 3, None),
        ("replan.dist=-1:2", "the dist coefficient must be >= 0", 13, None),
        ("horizon=0:11", "the horizon must be within 0..10 s, not 11", 11, None),
        ("horizn=0:1", "unknown parameter 'horizn'", 1, "did you mean horizon?"),
        ("replan.base=-1:2:log", "a log range needs LOW > 0", 13, None),
        ("R", "expected NAME=LOW:HIGH", 1, None),
    ],
)
def test_bad_space_values_are_refused_at_their_column(text, message, col, hint):
    with pytest.raises(UserError) as err:
        Space.parse(["d=0.02:0.1", text], CONTROLLERS)
    location, line, column, text_of, hint_of = _where(err)
    assert message in text_of
    assert (line, column) == (2, col)
    assert location.startswith(f"--space:2:{col}")
    if hint is not None:
        assert hint in (hint_of or "")


def test_d_r_and_t_together_a_repeat_and_no_space_are_refused():
    with pytest.raises(UserError, match="give two of d, R and t"):
        Space.parse(["d=0.02:0.1", "R=0.05:0.2", "t=0.1:0.3"], CONTROLLERS)
    with pytest.raises(UserError, match="already searched"):
        Space.parse(["R=0.05:0.2", "R=0.1,0.2"], CONTROLLERS)
    with pytest.raises(UserError, match="at least one --space"):
        Space.parse([], CONTROLLERS)


def test_a_space_reaching_a_point_a_task_file_refuses_is_refused():
    space = Space.parse(["t=0.1:0.3", "R=0.05:0.2"], CONTROLLERS)  # the corner t=0.1, R=0.2
    with pytest.raises(UserError, match="d = t - R") as err:
        space.check([BASE])
    assert err.value.diagnostics[0].location().startswith("--space:2:1")
    Space.parse(["d=0.02:0.1", "R=0.05:0.2"], CONTROLLERS).check([BASE])  # t = R + d > R


def test_the_reaction_range_of_a_space_is_r_plus_d_at_its_corners():
    low, high = Space.parse(["d=0.02:0.1", "R=0.05:0.2"], CONTROLLERS).reaction_range(BASE)
    assert (round(low, 9), round(high, 9)) == (0.07, 0.3)


def test_objectives_must_be_known_and_given_once():
    assert parse_objectives(["time", "min_separation"]) == ["time", "min_separation"]
    with pytest.raises(UserError) as err:
        parse_objectives(["time", "min_seperation"])
    assert _where(err)[1:3] == (2, 1)
    assert "did you mean min_separation?" in (_where(err)[4] or "")
    with pytest.raises(UserError, match="given twice"):
        parse_objectives(["time", "time"])
    with pytest.raises(UserError, match="at least one"):
        parse_objectives([])


def test_constraints_their_values_and_contradictions():
    no_fs, sp, limit = parse_constraints(["no_failsafe", "t>=S_p", "time<=20"])
    metrics = {"failsafe_rate": 0.0, "margin": -0.05, "time": 12.0}
    assert no_fs.value(metrics) == 0.0  # met: <= 0
    assert sp.value(metrics) == pytest.approx(0.05)  # broken by 5 cm
    assert limit.value(metrics) == pytest.approx(-8.0)
    assert limit.value({"time": float("nan")}) == float("inf")  # unknown: never met
    with pytest.raises(UserError, match="contradicts another constraint") as err:
        parse_constraints(["time>=30", "time<=20"])
    assert _where(err)[1:3] == (2, 1)
    with pytest.raises(UserError, match="between 0 and 1"):
        parse_constraints(["failsafe_rate>=1.5"])
    with pytest.raises(UserError, match="contradicts"):
        parse_constraints(["no_failsafe", "failsafe_rate>=0.5"])
    with pytest.raises(UserError, match="unknown metric"):
        parse_constraints(["speed<=2"])
    with pytest.raises(UserError, match="expected no_failsafe"):
        parse_constraints(["time"])


@given(st.text(max_size=40))
def test_any_space_text_is_a_parameter_or_a_located_error(text):
    try:
        param = parse_parameter(text, 1, CONTROLLERS)
    except UserError as exc:
        d = exc.diagnostics[0]
        assert d.file == "--space" and d.line == 1 and d.col >= 1
        assert d.code == "tune-space"
    else:
        assert param.low <= param.high
        assert param.choices is not None or param.low < param.high


_RANGE = st.tuples(
    st.floats(0.005, 0.5, allow_nan=False), st.floats(0.005, 0.5, allow_nan=False)
).filter(lambda r: r[0] < r[1])


@given(
    st.sampled_from([("d", "R"), ("t", "R"), ("d", "t"), ("t", "emergency_distance")]),
    _RANGE,
    _RANGE,
    st.lists(st.tuples(st.floats(0, 1), st.floats(0, 1)), min_size=1, max_size=20),
)
def test_a_space_that_passes_its_check_holds_only_points_a_task_file_accepts(
    names, first, second, fractions
):
    """The corner check is sound: no point inside an accepted box breaks a distance rule."""
    from paci_cli.sweep.grid import distances_of

    texts = [f"{names[0]}={first[0]!r}:{first[1]!r}", f"{names[1]}={second[0]!r}:{second[1]!r}"]
    space = Space.parse(texts, CONTROLLERS)
    try:
        space.check([BASE])
    except UserError:
        return  # refused before anything runs
    for a, b in fractions:
        point = {
            names[0]: first[0] + a * (first[1] - first[0]),
            names[1]: second[0] + b * (second[1] - second[0]),
        }
        d = distances_of(point, BASE)  # raises for a point a task file refuses
        assert d.reaction > d.inflation and d.emergency < d.reaction <= d.alert
