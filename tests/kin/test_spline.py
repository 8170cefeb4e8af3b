"""The retiming spline is scipy's not-a-knot CubicSpline (as toppra uses it), bit for bit."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import CubicSpline

from paci_cli.kin.spline import CubicPath


def _case(seed: int, n: int, dof: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    s = np.concatenate([[0.0], np.cumsum(rng.uniform(1e-3, 0.5, n - 1))])
    return s, rng.normal(0.0, 1.0, (n, dof))


@settings(max_examples=150, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), n=st.integers(2, 40), dof=st.integers(1, 7))
def test_values_and_derivatives_are_scipys_bit_for_bit(seed, n, dof):
    s, waypoints = _case(seed, n, dof)
    path = CubicPath(s, waypoints)
    spline = CubicSpline(s, waypoints)
    first, second = spline.derivative(), spline.derivative().derivative()
    rng = np.random.default_rng(seed + 1)
    # knots, between them, the ends and a little beyond them
    at = np.concatenate([s, rng.uniform(s[0] - 0.1, s[-1] + 0.1, 50), [s[-1]]])
    for order, expected in enumerate((spline, first, second)):
        assert np.array_equal(path(at, order), expected(at), equal_nan=True)
        assert np.array_equal(path(float(at[3]), order), expected(float(at[3])))
    assert path.dof == dof and list(path.path_interval) == [s[0], s[-1]]


@pytest.mark.parametrize("bad", [[0.0], [0.0, 0.0, 1.0], [0.0, np.inf], [1.0, 0.0]])
def test_positions_must_be_finite_and_increasing(bad):
    with pytest.raises(ValueError):
        CubicPath(np.array(bad), np.zeros((len(bad), 2)))
