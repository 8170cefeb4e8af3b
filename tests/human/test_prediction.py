"""Predictors, swept capsules and prediction error, without a robot."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.human.prediction import PREDICTORS, create
from paci_cli.human.prediction.base import Motion, Predictor
from paci_cli.human.prediction.kalman import KalmanPredictor
from paci_cli.human.prediction.separation import PredictionOverride, PredictionSetting, resolve
from paci_cli.human.prediction.swept import MAX_STEPS, swept_capsules
from paci_cli.human.prediction.tracking import ErrorTracker
from paci_cli.kin.collision import CapsuleSet

NAMES = ("forearm",)


def capsule(start, end, radius=0.045):
    return CapsuleSet(np.array([start], float), np.array([end], float), np.array([radius]))


def linear_samples(v, rate=5.0, count=10, noise=0.0, seed=0):
    """A forearm moving at constant velocity ``v`` [m/s], sampled at ``rate``, ±noise."""
    rng = np.random.default_rng(seed)
    a0, b0 = np.array([0.6, -0.3, 0.1]), np.array([0.6, 0.0, 0.1])
    out = []
    for k in range(count):
        t = k / rate
        jitter = rng.uniform(-noise, noise, 6) if noise > 0 else np.zeros(6)
        out.append((t, capsule(a0 + v * t + jitter[:3], b0 + v * t + jitter[3:])))
    return out


def test_builtin_predictors_are_registered():
    assert PREDICTORS.kinds()[:3] == ["none", "constant_velocity", "kalman"]
    for kind in PREDICTORS.kinds():
        assert isinstance(create(kind, 0.01), Predictor)
    assert PREDICTORS.suggest("kalmann") == "kalman"


@pytest.mark.parametrize("kind", ["none", "constant_velocity", "kalman"])
def test_a_still_part_is_forecast_where_it_is(kind):
    predictor = create(kind, 0.0)
    for t, c in linear_samples(np.zeros(3)):
        predictor.observe(t, NAMES, c)
    forecast = predictor.motion().at(1.0)
    np.testing.assert_allclose(forecast.starts, [[0.6, -0.3, 0.1]], atol=1e-9)
    np.testing.assert_allclose(forecast.ends, [[0.6, 0.0, 0.1]], atol=1e-9)


def test_constant_velocity_extrapolates_a_linear_motion_exactly():
    v = np.array([-0.8, 0.1, 0.0])
    predictor = create("constant_velocity", 0.0)
    samples = linear_samples(v)
    for t, c in samples:
        predictor.observe(t, NAMES, c)
    last_t, last = samples[-1]
    forecast = predictor.motion().at(0.5)
    np.testing.assert_allclose(forecast.starts[0], last.starts[0] + 0.5 * v, atol=1e-12)
    np.testing.assert_allclose(forecast.ends[0], last.ends[0] + 0.5 * v, atol=1e-12)
    assert predictor.motion().stamp == last_t


def test_a_part_seen_once_stands_still_and_a_vanished_part_is_forgotten():
    predictor = create("constant_velocity", 0.0)
    predictor.observe(0.0, NAMES, capsule([0, 0, 0], [1, 0, 0]))
    assert np.all(predictor.motion().speed == 0)
    predictor.observe(0.2, (), CapsuleSet(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0)))
    predictor.observe(0.4, NAMES, capsule([1, 0, 0], [2, 0, 0]))
    assert np.all(predictor.motion().speed == 0)  # re-appeared: no velocity from the old track


def test_kalman_converges_to_the_velocity_of_an_exact_source():
    v = np.array([-0.8, 0.1, 0.0])
    predictor = create("kalman", 0.0)
    for t, c in linear_samples(v, count=25):
        predictor.observe(t, NAMES, c)
    motion = predictor.motion()
    np.testing.assert_allclose(motion.start_velocity[0], v, atol=1e-3)
    np.testing.assert_allclose(motion.end_velocity[0], v, atol=1e-3)


def test_kalman_uncertainty_shrinks_with_samples_and_grows_with_the_lead():
    predictor = create("kalman", 0.01)
    sigmas = []
    for t, c in linear_samples(np.array([-0.5, 0, 0]), noise=0.01, count=12):
        predictor.observe(t, NAMES, c)
        sigmas.append(predictor.motion().sigma(0.5)[0])
    assert sigmas[-1] < sigmas[0]
    motion = predictor.motion()
    sigmas = [motion.sigma(lead)[0] for lead in (0.0, 0.25, 0.5, 1.0)]
    assert all(a < b for a, b in itertools.pairwise(sigmas))


def _rms_error(predictor, noise, seed):
    v = np.array([-0.6, 0.2, 0.0])
    samples = linear_samples(v, count=40, noise=noise, seed=seed)
    truth = linear_samples(v, count=43)
    errors = []
    for k, (t, c) in enumerate(samples[:-1]):
        predictor.observe(t, NAMES, c)
        if k >= 5:
            guess = predictor.motion().at(0.6)  # three samples ahead
            errors.append(np.linalg.norm(guess.starts[0] - truth[k + 3][1].starts[0]))
    return float(np.sqrt(np.mean(np.square(errors))))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_kalman_forecasts_a_noisy_linear_motion_better_than_finite_differences(seed):
    """Model-matched (a small process noise for a straight motion), the filter averages noise."""
    kalman = _rms_error(KalmanPredictor(0.01, process_noise=0.01), 0.01, seed)
    assert kalman < 0.7 * _rms_error(create("constant_velocity", 0.01), 0.01, seed)


@settings(max_examples=60, deadline=None)
@given(
    v=st.lists(st.floats(-2.0, 2.0), min_size=6, max_size=6),
    radius=st.floats(0.01, 0.2),
    horizon=st.floats(0.01, 2.0),
    tau=st.floats(0.0, 1.0),
    u=st.floats(0.0, 1.0),
    direction=st.lists(st.floats(-1, 1), min_size=3, max_size=3),
)
def test_swept_capsules_contain_the_part_at_every_lead_of_the_horizon(
    v, radius, horizon, tau, u, direction
):
    """Safety: a point of the forecast capsule at any lead in [0, h] lies in the swept union."""
    motion = Motion(
        0.0,
        NAMES,
        np.array([[0.5, -0.2, 0.1]]),
        np.array([[0.5, 0.1, 0.1]]),
        np.array([v[:3]]),
        np.array([v[3:]]),
        np.array([radius]),
        np.zeros((1, 4)),
    )
    swept = swept_capsules(motion, horizon, uncertain=False)
    assert 2 <= len(swept.radii) <= MAX_STEPS + 1
    at = motion.at(tau * horizon)
    axis = (1 - u) * at.starts[0] + u * at.ends[0]
    d = np.array(direction)
    point = axis + (radius * d / np.linalg.norm(d) if np.linalg.norm(d) > 1e-6 else 0.0)
    gaps = []
    for a, b, r in zip(swept.starts, swept.ends, swept.radii, strict=True):
        ab = b - a
        s = 0.0 if ab @ ab < 1e-18 else np.clip((point - a) @ ab / (ab @ ab), 0.0, 1.0)
        gaps.append(np.linalg.norm(point - (a + s * ab)) - r)
    assert min(gaps) <= 1e-9


def test_swept_capsules_of_an_uncertain_forecast_are_inflated():
    predictor = create("kalman", 0.02)
    for t, c in linear_samples(np.array([-0.5, 0, 0]), noise=0.0, count=4):
        predictor.observe(t, NAMES, c)
    motion = predictor.motion()
    plain = swept_capsules(motion, 0.5, uncertain=False)
    inflated = swept_capsules(motion, 0.5, uncertain=True)
    assert inflated.radii[0] == plain.radii[0]  # the sensed capsule as it is
    assert np.all(inflated.radii[1:] > plain.radii[1:])
    leads = np.linspace(0.0, 0.5, len(plain.radii))
    floor = motion.sigma(0.0)[0] ** 2
    expected = [np.sqrt(motion.sigma(lead)[0] ** 2 - floor) for lead in leads]
    np.testing.assert_allclose(inflated.radii - plain.radii, expected, rtol=1e-9)


def test_prediction_error_is_zero_once_the_velocity_is_known_and_hold_error_is_the_travel():
    v = np.array([-0.5, 0.0, 0.0])
    tracker = ErrorTracker(0.4)
    predictor = create("constant_velocity", 0.0)
    for t, c in linear_samples(v, count=10):
        tracker.observe(t, NAMES, c)
        predictor.observe(t, NAMES, c)
        tracker.forecast(predictor.motion())
    error = tracker.parts["forearm"]
    assert error.count == 8  # samples 0..7 are scored by samples 2..9
    assert error.total == pytest.approx(0.5 * 0.4, abs=1e-12)  # only the first: no velocity yet
    assert error.largest == pytest.approx(0.5 * 0.4, abs=1e-12)
    assert error.hold_mean == pytest.approx(0.5 * 0.4, abs=1e-12)


def test_settings_are_checked_and_resolved():
    with pytest.raises(ValueError, match="did you mean 'kalman'"):
        PredictionSetting("kalmann", 0.5)
    with pytest.raises(ValueError, match="horizon"):
        PredictionSetting("kalman", -1.0)
    assert not PredictionSetting("kalman", 0.0).active
    assert not PredictionSetting("none", 1.0).active
    plan_side = PredictionSetting("constant_velocity", 0.3)
    assert resolve(plan_side, None) == plan_side
    assert resolve(plan_side, PredictionOverride(horizon=0.6)) == PredictionSetting(
        "constant_velocity", 0.6
    )
    assert resolve(plan_side, PredictionOverride("kalman", None)) == PredictionSetting(
        "kalman", 0.3
    )
