"""kin.planning's whole-path numpy steps give the one-at-a-time results, bit for bit.

The occupancy-volume candidates and online attempts count every validity check into the plan
or the simulated latency, so a motion check must ask the same configurations in the same order
and a densified path must hold the same bits as the original per-configuration code (kept here
as the reference).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.kin import planning

DOF = 3


def reference_motion_free(
    check: Callable[[np.ndarray], bool], a: np.ndarray, b: np.ndarray, resolution: float
) -> bool:
    steps = max(1, math.ceil(float(np.max(np.abs(b - a))) / resolution))
    return all(check(a + (b - a) * (k / steps)) for k in range(1, steps + 1))


def reference_densify(path: np.ndarray, step: float) -> np.ndarray:
    path = np.asarray(path, dtype=float)
    out = [path[:1]]
    for a, b in itertools.pairwise(path):
        n = max(1, math.ceil(float(np.max(np.abs(b - a))) / step))
        out.append(a + (b - a) * (np.arange(1, n + 1) / n)[:, None])
    return np.concatenate(out)


class _Logged:
    """A joint-space check with balls as obstacles that records what it was asked."""

    def __init__(self, seed: int, count: int) -> None:
        rng = np.random.default_rng(seed)
        self.centres = rng.uniform(-0.8, 0.8, (count, DOF))
        self.radii = rng.uniform(0.2, 0.8, count)
        self.asked: list[bytes] = []

    def __call__(self, q: np.ndarray) -> bool:
        self.asked.append(np.asarray(q, dtype=float).tobytes())
        gaps = np.linalg.norm(self.centres - q, axis=1)
        return bool(np.all(gaps > self.radii))


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    points=st.integers(1, 12),
    step=st.sampled_from([0.01, 0.05, 0.3]),
)
def test_densify_is_bitwise_the_per_edge_code(seed: int, points: int, step: float) -> None:
    path = np.random.default_rng(seed).uniform(-2.0, 2.0, (points, DOF))
    path[1::3] = path[0::3][: len(path[1::3])]  # repeated points: zero-length edges
    ours, theirs = planning.densify(path, step), reference_densify(path, step)
    assert ours.shape == theirs.shape
    assert ours.tobytes() == theirs.tobytes()


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), resolution=st.sampled_from([0.02, 0.1, 1.0]))
def test_motion_checks_ask_what_the_per_configuration_code_asked(
    seed: int, resolution: float
) -> None:
    a, b = np.random.default_rng(seed).uniform(-2.0, 2.0, (2, DOF))
    ours, theirs = _Logged(seed, 3), _Logged(seed, 3)
    assert planning.motion_free(ours, a, b, resolution) == reference_motion_free(
        theirs, a, b, resolution
    )
    assert ours.asked == theirs.asked
