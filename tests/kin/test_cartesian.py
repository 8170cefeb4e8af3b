"""Tool lines: following the previous sample's IK branch gives what solving every branch gives."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.kin.cartesian import LineFailed, LineOptions, follow_line
from paci_cli.kin.collision import CollisionWorld
from paci_cli.kin.ik import IkFailed, IkOptions, analytic_solver, solve_ik
from paci_cli.kin.ik_edo import BRANCHES


def _follow_every_branch(robot, world, q_start, goal):
    """The tool line as solved before branch following: every solution at every sample."""
    options = LineOptions()
    start = robot.tool_pose(q_start)
    delta = start.actInv(goal)
    distance = float(np.linalg.norm(goal.translation - start.translation))
    angle = float(np.linalg.norm(pin.log3(delta.rotation)))
    n = max(1, int(np.ceil(max(distance / options.position_step, angle / options.rotation_step))))
    local = IkOptions(random_seeds=0, fallback_seeds=0, max_iterations=60)
    q = np.array(q_start, dtype=float)
    out = [q]
    for k in range(1, n + 1):
        fraction = k / n
        pose = start * pin.exp6(pin.log6(delta) * fraction)
        pose.translation = start.translation + (goal.translation - start.translation) * fraction
        try:
            solution = solve_ik(robot, pose, q, local)[0].q
        except IkFailed:
            return ("unreachable", fraction)
        if float(np.max(np.abs(solution - q))) > options.max_joint_jump:
            return ("discontinuous", fraction)
        if world.in_collision(solution):
            return ("collision", fraction)
        q = solution
        out.append(q)
    return np.array(out)


@pytest.fixture(scope="module")
def world(edo):
    return CollisionWorld(edo, [])


@settings(max_examples=120, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    move=st.tuples(*[st.floats(-0.12, 0.12)] * 3),
    turn=st.tuples(*[st.floats(-0.6, 0.6)] * 3),
)
def test_a_tool_line_is_the_one_every_branch_gives(edo, world, seed, move, turn):
    q_start = np.random.default_rng(seed).uniform(edo.lower + 0.1, edo.upper - 0.1)
    start = edo.tool_pose(q_start)
    goal = pin.SE3(start.rotation @ pin.exp3(np.array(turn)), start.translation + np.array(move))
    expected = _follow_every_branch(edo, world, q_start, goal)
    try:
        path = follow_line(edo, world, q_start, goal)
    except LineFailed as exc:
        assert isinstance(expected, tuple), f"failed ({exc}) where every branch did not"
        assert (exc.reason, exc.fraction) == expected
    else:
        assert isinstance(expected, np.ndarray), f"followed where every branch gave {expected}"
        assert np.array_equal(path, expected)  # the same configurations, bit for bit


@settings(max_examples=100, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), nudge=st.floats(0.0, 1.0))
def test_a_branch_solution_is_taken_only_when_no_other_is_nearer(edo, seed, nudge):
    solver = analytic_solver(edo)
    rng = np.random.default_rng(seed)
    q = rng.uniform(edo.lower + 0.05, edo.upper - 0.05)
    target = edo.tool_pose(q)
    q_ref = q + rng.normal(0.0, nudge, 6)
    every = solve_ik(edo, target, q_ref)
    for branch in BRANCHES:
        found = solver.nearest_on_branch(target, q_ref, branch)
        if found is not None:
            assert np.array_equal(found, every[0].q)
    own = solver.branch_of_solution(target, every[0].q)
    assert own is not None  # every closed-form solution belongs to a branch


@pytest.mark.parametrize(
    ("joint", "values"),
    [(4, (-0.08, 0.08)), (4, (0.3, -0.3)), (2, (-0.2, 0.25)), (0, (0.0, 0.4))],
    ids=["across-the-wrist-singularity", "wrist-flip", "elbow", "shoulder"],
)
def test_lines_near_singularities_are_the_ones_every_branch_gives(edo, world, joint, values):
    q_start = np.array([0.3, 0.4, 0.6, 0.2, 0.5, -0.4])
    q_goal = q_start.copy()
    q_start[joint], q_goal[joint] = values
    goal = edo.tool_pose(q_goal)
    expected = _follow_every_branch(edo, world, q_start, goal)
    try:
        path = follow_line(edo, world, q_start, goal)
    except LineFailed as exc:
        assert (exc.reason, exc.fraction) == expected
    else:
        assert np.array_equal(path, expected)
