"""IK: round trips on seeded random configurations (hypothesis), nearest solution, failure."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from paci_cli.kin.ik import IkFailed, IkOptions, solve_ik


def _random_q(edo, seed: int, margin: float = 0.05) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.uniform(edo.lower + margin, edo.upper - margin)


@pytest.fixture(scope="session", params=["edo", "edo_numeric"])
def robot(request):
    return request.getfixturevalue(request.param)


@pytest.mark.slow
@settings(max_examples=200, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_ik_reaches_the_pose_of_any_configuration(robot, seed):
    edo = robot
    q = _random_q(edo, seed)
    target = edo.tool_pose(q)
    solutions = solve_ik(edo, target, np.zeros(6))
    reached = edo.tool_pose(solutions[0].q)
    assert np.linalg.norm(reached.translation - target.translation) < 2e-4
    assert np.linalg.norm(pin.log3(reached.rotation.T @ target.rotation)) < 2e-3
    assert edo.within_limits(solutions[0].q)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_ik_seeded_nearby_returns_the_nearby_branch(robot, seed):
    edo = robot
    q = _random_q(edo, seed, margin=0.2)
    # near the wrist (q5 = 0) and elbow (q3 = 0, arm straight) singularities the solutions
    # form a continuum: there is no single branch to return to
    assume(abs(np.sin(q[4])) > 0.15 and abs(np.sin(q[2])) > 0.15)
    nudge = np.random.default_rng(seed + 1).normal(0, 0.02, 6)
    solutions = solve_ik(edo, edo.tool_pose(q), q + nudge)
    assert np.linalg.norm(solutions[0].q - q) < 0.05
    distances = [s.distance for s in solutions]
    assert distances == sorted(distances)


def test_unreachable_pose_raises_with_the_residual(robot):
    edo = robot
    target = pin.SE3(np.eye(3), np.array([2.0, 0.0, 0.3]))
    with pytest.raises(IkFailed) as err:
        solve_ik(edo, target, np.zeros(6))
    assert err.value.position_error > 1.0


def test_same_inputs_same_solution(edo):
    target = edo.tool_pose(np.array([0.3, 0.5, 0.9, 0.1, 0.7, 0.2]))
    a = solve_ik(edo, target, np.zeros(6))
    b = solve_ik(edo, target, np.zeros(6))
    assert np.array_equal(a[0].q, b[0].q)


@settings(max_examples=100, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_closed_form_finds_every_branch_the_numerical_solver_finds(edo, edo_numeric, seed):
    q = _random_q(edo, seed)
    assume(abs(np.sin(q[4])) > 0.15 and abs(np.sin(q[2])) > 0.15)  # isolated solutions only
    target = edo.tool_pose(q)
    exact = [s.q for s in solve_ik(edo, target, q)]
    assert any(np.linalg.norm(e - q) < 1e-6 for e in exact)  # the configuration itself
    for numeric in solve_ik(edo_numeric, target, np.zeros(6)):
        assert min(np.linalg.norm(numeric.q - e) for e in exact) < 1e-2


def test_closed_form_handles_the_wrist_singularity(edo):
    q = np.radians([20, 40, 50, 0, 0, 30])
    solutions = solve_ik(edo, edo.tool_pose(q), q)
    reached = edo.tool_pose(solutions[0].q)
    assert np.allclose(reached.homogeneous, edo.tool_pose(q).homogeneous, atol=1e-9)


def test_options_are_checked_when_built():
    with pytest.raises(ValueError):
        IkOptions(max_iterations=0)
