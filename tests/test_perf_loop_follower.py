"""The follower's scalar admissibility test decides exactly as the vectorised excess does.

:meth:`Follower._fits` replaces ``_excess(advance)[0] <= 1`` inside the bisection of a stop
or a resume with the same IEEE arithmetic on Python floats; any disagreement would move a
stop's commands, so it is checked on seeded random references, states and advances, on and
off the plan's grid, at and past both ends.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.run.follower import Command, Follower, Reference

STEP = 0.01


def _reference(seed: int, n: int, joints: int) -> Reference:
    rng = np.random.default_rng(seed)
    t = np.arange(n) * STEP
    s = 0.5 - 0.5 * np.cos(np.pi * t / max(t[-1], STEP))
    q = np.outer(s, rng.uniform(-1.0, 1.0, joints)) + rng.uniform(-1.0, 1.0, joints)
    qd = np.gradient(q, STEP, axis=0) if n > 1 else np.zeros_like(q)
    qdd = np.gradient(qd, STEP, axis=0) if n > 1 else np.zeros_like(q)
    return Reference(t, q, qd, qdd)


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    n=st.integers(1, 40),
    joints=st.integers(1, 7),
    tau=st.floats(-0.02, 0.5, allow_nan=False),
    advances=st.lists(st.floats(0.0, 0.012, allow_nan=False), min_size=1, max_size=20),
    dt=st.sampled_from([STEP, 0.02, 0.005]),
    limit=st.floats(0.5, 200.0),
)
def test_fits_decides_as_the_excess(seed, n, joints, tau, advances, dt, limit):
    reference = _reference(seed, n, joints)
    rng = np.random.default_rng(seed + 1)
    last = Command(
        reference.q[0] + rng.uniform(-1e-3, 1e-3, joints),
        rng.uniform(-0.5, 0.5, joints),
        np.zeros(joints),
    )
    follower = Follower(reference, np.full(joints, limit), last)
    follower.tau = min(max(tau, 0.0), reference.duration)
    scaled = [x * dt for x in follower.limits.tolist()]
    follower._last_lists = (last.q.tolist(), last.qd.tolist(), scaled)
    for advance in advances:
        assert follower._fits(advance, dt) == (follower._excess(advance, dt)[0] <= 1.0)


@settings(max_examples=30, deadline=None)
@given(
    seed=st.integers(0, 1000),
    n=st.integers(5, 80),
    rates=st.lists(st.sampled_from([1.0, 1.0, 0.0, 0.0, 0.3, 0.7]), min_size=1, max_size=150),
)
def test_stops_and_resumes_match_a_plain_bisection(seed, n, rates):
    """Every command equals the one the bisection over ``_excess`` alone would choose."""

    class Plain(Follower):
        def _choose(self, target: float, dt: float):  # the bisection as it was, vectorised
            excess, q = self._excess(target, dt)
            if excess <= 1.0:
                return target, q
            low = self._advance
            low_excess, low_q = self._excess(low, dt)
            if low_excess > 1.0:
                candidates = [low + (target - low) * k / 8 for k in range(9)]
                scored = [(*self._excess(c, dt), c) for c in candidates]
                best = min(scored, key=lambda s: s[0])
                return best[2], best[1]
            high = target
            for _ in range(12):
                middle = 0.5 * (low + high)
                excess, q = self._excess(middle, dt)
                if excess <= 1.0:
                    low, low_q = middle, q
                else:
                    high = middle
            return low, low_q

    reference = _reference(seed, n, 3)
    fast, plain = Follower(reference, np.full(3, 20.0)), Plain(reference, np.full(3, 20.0))
    for rate in rates:
        a, b = fast.step(STEP, rate), plain.step(STEP, rate)
        for x, y in zip(a, b, strict=True):
            assert x.tobytes() == y.tobytes()
        assert fast.tau == plain.tau and fast.sigma == plain.sigma
