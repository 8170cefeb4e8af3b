"""kin.planning_fast gives what kin.planning gives: the same checks, counts and path bits."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.kin import planning, planning_fast
from paci_cli.kin.planning import NoPathFound, PlannerOptions

DOF = 3
LOWER, UPPER = np.full(DOF, -3.0), np.full(DOF, 3.0)


def _balls(seed: int, count: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.uniform(-0.8, 0.8, (count, DOF)), rng.uniform(0.2, 0.8, count)


class _Logged:
    """A joint-space check with balls as obstacles that records what it was asked."""

    def __init__(self, centres: np.ndarray, radii: np.ndarray) -> None:
        self.centres, self.radii = centres, radii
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
def test_densify_is_bitwise_the_same(seed: int, points: int, step: float) -> None:
    path = np.random.default_rng(seed).uniform(-2.0, 2.0, (points, DOF))
    path[1::3] = path[0::3][: len(path[1::3])]  # repeated points: zero-length edges
    ours, theirs = planning_fast.densify(path, step), planning.densify(path, step)
    assert ours.shape == theirs.shape
    assert ours.tobytes() == theirs.tobytes()


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), resolution=st.sampled_from([0.02, 0.1, 1.0]))
def test_motion_checks_ask_the_same_configurations(seed: int, resolution: float) -> None:
    rng = np.random.default_rng(seed)
    a, b = rng.uniform(-2.0, 2.0, (2, DOF))
    ours, theirs = _Logged(*_balls(seed, 3)), _Logged(*_balls(seed, 3))
    assert planning_fast.motion_free(ours, a, b, resolution) == planning.motion_free(
        theirs, a, b, resolution
    )
    assert ours.asked == theirs.asked


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(1, 2**31 - 1), balls=st.integers(1, 6))
def test_planning_gives_the_same_path_and_counts(seed: int, balls: int) -> None:
    """Straight, planned and shortened, or not found: the same outcome, checks and bits."""
    centres, radii = _balls(seed, balls)
    rng = np.random.default_rng(seed + 1)
    across = rng.normal(size=DOF)
    start = 2.2 * across / np.linalg.norm(across) + rng.uniform(-0.3, 0.3, DOF)
    goal = -start + rng.uniform(-0.3, 0.3, DOF)
    options = PlannerOptions(budget=3000, seed=seed % 1000 + 1, shortcut_tries=40)
    outcomes = []
    for module in (planning_fast, planning):
        check = _Logged(centres, radii)
        if not (check(start) and check(goal)):
            return  # both must be free (the planners' precondition)
        check.asked.clear()
        try:
            result = module.plan_joint_path(check, start, goal, LOWER, UPPER, options)
        except NoPathFound as exc:
            outcomes.append(("none", exc.validity_checks, check.asked))
            continue
        outcomes.append(
            (
                result.path.tobytes(),
                (result.straight_line, result.validity_checks, result.length),
                check.asked,
            )
        )
    assert outcomes[0] == outcomes[1]
