"""Paths computed per path at once give the points the per-edge, per-point formulas gave.

``densify`` and ``motion_free`` compute every point of a path or a motion with one numpy
expression; the plans, the checks an attempt counts and its latency rely on those being the
very points (bit for bit, in the same order) of the formulas they replaced.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.kin.planning import densify, motion_free


def densify_per_edge(path: np.ndarray, step: float) -> np.ndarray:
    """The former implementation: one edge at a time."""
    out = [path[:1]]
    for a, b in itertools.pairwise(path):
        n = max(1, math.ceil(float(np.max(np.abs(b - a))) / step))
        fractions = np.arange(1, n + 1) / n
        out.append(a + (b - a) * fractions[:, None])
    return np.concatenate(out)


def motion_points(a: np.ndarray, b: np.ndarray, resolution: float) -> list[bytes]:
    """The former implementation's points, one at a time."""
    steps = max(1, math.ceil(float(np.max(np.abs(b - a))) / resolution))
    return [(a + (b - a) * (k / steps)).tobytes() for k in range(1, steps + 1)]


paths = st.integers(1, 10).flatmap(
    lambda n: st.lists(
        st.lists(st.floats(-3.2, 3.2), min_size=6, max_size=6), min_size=n, max_size=n
    )
)
steps = st.sampled_from([0.05, 0.02, 0.013, 0.5])


@settings(max_examples=200, deadline=None)
@given(path=paths, step=steps, grid=st.booleans())
def test_densify_gives_the_per_edge_points(path, step, grid):
    p = np.array(path)
    if grid:  # edges that are whole multiples of the step (the ceil on its boundary)
        p = np.round(p / step) * step
    assert densify(p, step).tobytes() == densify_per_edge(p, step).tobytes()


@settings(max_examples=200, deadline=None)
@given(path=paths, resolution=steps, blocked=st.integers(0, 400))
def test_motion_free_checks_the_same_points_in_order_up_to_the_first_blocked(
    path, resolution, blocked
):
    p = np.array(path)
    a, b = p[0], p[-1]
    expected = motion_points(a, b, resolution)
    seen: list[bytes] = []

    def check(q: np.ndarray) -> bool:
        seen.append(q.tobytes())
        return len(seen) != blocked

    free = motion_free(check, a, b, resolution)
    assert free == (not 1 <= blocked <= len(expected))
    assert seen == expected[: blocked if not free else len(expected)]


@settings(max_examples=100, deadline=None)
@given(path=paths, resolution=steps, blocked=st.integers(0, 400))
def test_counted_motion_checks_count_each_point_checked(path, resolution, blocked):
    from paci_cli.kin.planning import _Counter

    p = np.array(path)
    seen: list[bytes] = []

    def check(q: np.ndarray) -> bool:
        seen.append(q.tobytes())
        return len(seen) != blocked

    counter = _Counter(check)
    counter(p[0])  # a check made before counts too
    free = motion_free(counter, p[0], p[-1], resolution)
    assert counter.calls == len(seen)
    assert seen[1:] == motion_points(p[0], p[-1], resolution)[: len(seen) - 1]
    assert free == (not 1 <= blocked <= len(seen) or blocked == 1)
