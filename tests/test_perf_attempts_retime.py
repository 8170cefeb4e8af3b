"""A spline evaluated at several orders at once gives what separate calls give, bit for bit.

The retiming's limit check and its samples evaluate q, dq/ds and d2q/ds2 at the same path
positions; locating them once must not change a single bit of the trajectories plans and
runs hold.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.kin.spline import CubicPath

waypoints = st.integers(2, 12).flatmap(
    lambda n: st.lists(
        st.lists(st.floats(-3.2, 3.2), min_size=6, max_size=6), min_size=n, max_size=n
    )
)


@settings(max_examples=150, deadline=None)
@given(
    points=waypoints,
    gaps=st.lists(st.floats(1e-3, 2.0), min_size=11, max_size=11),
    at=st.lists(st.floats(-0.5, 25.0), min_size=1, max_size=40),
    orders=st.sampled_from([(0, 1, 2), (1, 2), (2,), (0,), (2, 0)]),
)
def test_orders_at_once_are_the_separate_calls(points, gaps, at, orders):
    y = np.array(points)
    s = np.concatenate([[0.0], np.cumsum(gaps[: len(y) - 1])])
    path = CubicPath(s, y)
    positions = np.array(at)  # inside, on the knots' sides and beyond both ends
    together = path.orders(positions, orders)
    for order, values in zip(orders, together, strict=True):
        assert values.tobytes() == path(positions, order).tobytes()
        assert values.shape == (len(positions), 6)


def test_orders_on_the_knots_are_the_separate_calls():
    rng = np.random.default_rng(3)
    y = rng.uniform(-2.0, 2.0, (9, 6))
    s = np.concatenate([[0.0], np.cumsum(rng.uniform(0.01, 0.3, 8))])
    path = CubicPath(s, y)
    q, q_s, q_ss = path.orders(s, (0, 1, 2))
    assert q.tobytes() == path(s).tobytes()
    assert q_s.tobytes() == path(s, 1).tobytes()
    assert q_ss.tobytes() == path(s, 2).tobytes()
    np.testing.assert_allclose(q, y, atol=1e-9)  # through its waypoints
