"""The planning-latency model: from work to simulated seconds, and the option that picks it."""

from __future__ import annotations

import pytest

from paci_cli.run.latency import (
    CHECK_COST_OVERHEAD,
    CHECK_COST_PER_PAIR,
    MEASURED_CHECK_COST,
    LatencyModel,
    parse_latency,
)


def test_the_latency_grows_with_the_work_done():
    model = LatencyModel()
    none = model.latency(0, 0)
    assert none == model.setup
    assert model.latency(1000, 0) == pytest.approx(none + 1000 * model.per_check)
    assert model.latency(1000, 100) == pytest.approx(
        none + 1000 * model.per_check + 100 * model.per_gridpoint
    )


def test_a_fixed_latency_ignores_the_work():
    fixed = LatencyModel.fixed(0.5)
    assert fixed.latency(0, 0) == fixed.latency(10**6, 10**4) == 0.5
    with pytest.raises(ValueError):
        LatencyModel.fixed(-0.1)


def test_a_robot_without_a_measured_cost_is_estimated_from_its_collision_pairs():
    assert LatencyModel.for_robot("edo", 999).per_check == MEASURED_CHECK_COST["edo"]
    other = LatencyModel.for_robot("some-urdf-robot", 200)
    assert other.per_check == pytest.approx(CHECK_COST_OVERHEAD + 200 * CHECK_COST_PER_PAIR)


@pytest.mark.parametrize(
    ("text", "value"), [("model", None), ("MODEL", None), ("0", 0.0), ("0.25", 0.25)]
)
def test_the_option_is_model_or_seconds(text, value):
    assert parse_latency(text) == value


@pytest.mark.parametrize("text", ["-1", "inf", "nan", "fast", ""])
def test_other_option_values_are_refused(text):
    with pytest.raises(ValueError):
        parse_latency(text)
