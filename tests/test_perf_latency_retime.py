"""Cheaper online attempts keep every number: the retiming's limit check, the planner's counts.

An online attempt's detour and its work (validity checks, gridpoints) go into the run's
events and its simulated latency; the faster limit check and the planner's direct collision
calls must give exactly what the plain computations give.
"""

from __future__ import annotations

from itertools import pairwise

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.kin.planning import Clear, _Counter, motion_free, plan_joint_path, shortcut
from paci_cli.kin.retime import RetimeOptions, _ConstAccelProfile, retime_path
from paci_cli.kin.spline import CubicPath

waypoints = st.integers(2, 10).flatmap(
    lambda n: st.lists(
        st.lists(st.floats(-3.0, 3.0), min_size=6, max_size=6), min_size=n, max_size=n
    )
)


@settings(max_examples=100, deadline=None)
@given(
    points=waypoints,
    gaps=st.lists(st.floats(1e-3, 1.5), min_size=9, max_size=9),
    at=st.lists(st.floats(-0.5, 15.0), min_size=1, max_size=30),
)
def test_the_joint_by_joint_layout_holds_the_same_numbers(points, gaps, at):
    y = np.array(points)
    s = np.concatenate([[0.0], np.cumsum(gaps[: len(y) - 1])])
    path = CubicPath(s, y)
    positions = np.array(at)
    by_joint = path.orders_by_joint(positions, (1, 2))
    for order, values in zip((1, 2), by_joint, strict=True):
        assert values.shape == (6, len(positions))
        assert np.ascontiguousarray(values.T).tobytes() == path(positions, order).tobytes()


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    points=st.integers(3, 12),
    velocity=st.floats(0.2, 3.0),
    acceleration=st.floats(0.5, 10.0),
)
def test_the_limit_check_finds_the_ratios_of_the_evaluated_profile(
    seed, points, velocity, acceleration
):
    rng = np.random.default_rng(seed)
    waypoints = np.cumsum(rng.uniform(-0.4, 0.4, (points, 6)), axis=0)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(waypoints, axis=0), axis=1))])
    spline = CubicPath(s, waypoints)
    grid = np.linspace(0.0, s[-1], 30)
    sd = np.concatenate([[0.0], rng.uniform(0.05, 2.0, 28), [0.0]])
    profile = _ConstAccelProfile(grid, sd)
    times = np.linspace(0.0, profile.duration, 400)
    v_lim = rng.uniform(0.5, 1.5, 6) * velocity
    a_lim = rng.uniform(0.5, 1.5, 6) * acceleration
    _, qd, qdd = profile.evaluate(spline, times, positions=False)
    expected = (float(np.max(np.abs(qd) / v_lim)), float(np.max(np.abs(qdd) / a_lim)))
    assert profile.limit_ratios(spline, times, v_lim, a_lim) == expected


def test_retiming_keeps_within_the_limits_and_ends_at_rest_on_the_goal():
    rng = np.random.default_rng(4)
    path = np.cumsum(rng.uniform(-0.05, 0.05, (60, 6)), axis=0)
    v_lim, a_lim = np.full(6, 1.0), np.full(6, 3.0)
    out = retime_path(path, v_lim, a_lim, RetimeOptions(step=0.01, gridpoints_per_rad=50.0))
    assert np.all(np.abs(out.qd) <= v_lim * (1 + 1e-9))
    assert np.all(np.abs(out.qdd) <= a_lim * (1 + 1e-2))  # sampled; checked densely at 500 Hz
    assert np.array_equal(out.q[-1], path[-1]) and not out.qd[-1].any()


def blocked_by(centre: np.ndarray, radius: float):
    def collides(q: np.ndarray) -> bool:
        return bool(np.linalg.norm(q - centre) < radius)

    return collides


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000), radius=st.floats(0.05, 1.2))
def test_a_clear_check_counts_and_answers_as_the_plain_function(seed, radius):
    rng = np.random.default_rng(seed)
    collides = blocked_by(rng.uniform(-0.5, 0.5, 6), radius)
    path = rng.uniform(-1.5, 1.5, (8, 6))
    direct, plain = _Counter(Clear(collides)), _Counter(lambda q: not collides(q))
    for a, b in pairwise(path):
        assert motion_free(direct, a, b, 0.02) == motion_free(plain, a, b, 0.02)
        assert direct.calls == plain.calls
    assert np.array_equal(shortcut(path, direct, 0.05), shortcut(path, plain, 0.05))
    assert direct.calls == plain.calls


def test_the_planner_gives_the_same_path_and_count_through_a_clear_check():
    collides = blocked_by(np.zeros(6), 0.6)
    start, goal = np.full(6, -0.8), np.full(6, 0.8)
    lower, upper = np.full(6, -2.0), np.full(6, 2.0)
    direct = plan_joint_path(Clear(collides), start, goal, lower, upper)
    plain = plan_joint_path(lambda q: not collides(q), start, goal, lower, upper)
    assert not direct.straight_line
    assert direct.validity_checks == plain.validity_checks
    assert np.array_equal(direct.path, plain.path)
