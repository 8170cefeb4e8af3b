"""A command's velocity and acceleration are exactly the finite differences of the positions.

The follower takes a cheaper way on the common cycle (full speed on the plan's own samples,
differences computed once per reference); a drive sees only positions, so what is relied on
is that ``qd`` and ``qdd`` are, to the bit, (q - q_prev) / dt and (qd - qd_prev) / dt.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.run.follower import Command, Follower, Reference

STEP = 0.01


def _reference(seed: int, n: int) -> Reference:
    rng = np.random.default_rng(seed)
    t = np.arange(n) * STEP
    s = 0.5 - 0.5 * np.cos(np.pi * t / t[-1])  # at rest at both ends
    q = np.outer(s, rng.uniform(-1.0, 1.0, 3)) + rng.uniform(-1.0, 1.0, 3)
    qd = np.gradient(q, STEP, axis=0)
    return Reference(t, q, qd, np.gradient(qd, STEP, axis=0))


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 1000),
    n=st.integers(2, 60),
    rates=st.lists(st.sampled_from([1.0, 1.0, 1.0, 0.0, 0.5]), min_size=1, max_size=120),
    moving_start=st.booleans(),
)
def test_commands_are_the_finite_differences_of_positions(seed, n, rates, moving_start):
    reference = _reference(seed, n)
    initial = None
    if moving_start:
        q0 = reference.q[0]
        initial = Command(q0 - 1e-4, np.full(3, 1e-2), np.zeros(3))
    follower = Follower(reference, np.full(3, 50.0), initial)
    previous = follower.last
    for rate in rates:
        command = follower.step(STEP, rate)
        assert np.array_equal(command.qd, (command.q - previous.q) / STEP)
        assert np.array_equal(command.qdd, (command.qd - previous.qd) / STEP)
        previous = command
    if all(r == 1.0 for r in rates) and not moving_start and len(rates) >= n:
        assert follower.done
        assert np.array_equal(previous.q, reference.q[-1])
