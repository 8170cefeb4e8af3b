"""The distance query gives the last value again for unchanged joints, capsules and payload.

A robot at rest between two sensor samples asks the same question every cycle; the answer is
kept, and must be exactly what a fresh query says, and never survive a change of the capsules,
the payload or the joints.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from paci_cli.kin.collision import CapsuleSet, DistanceQuery

PAYLOAD = 0.026


def _capsules(rng: np.random.Generator, edo: Any, q: np.ndarray, n: int = 3) -> CapsuleSet:
    near = edo.tool_pose(q).translation + rng.uniform(-0.3, 0.3, (n, 3))
    return CapsuleSet(near, near + rng.normal(0, 0.1, (n, 3)), rng.uniform(0.02, 0.06, n))


def _fresh(edo: Any, q: np.ndarray, capsules: CapsuleSet, carrying: bool) -> float:
    query = DistanceQuery(edo, PAYLOAD)
    query.set_carrying(carrying)
    query.set_capsules(capsules)
    return query.distance(q)


@given(
    seed=st.integers(0, 2**16),
    script=st.lists(st.sampled_from(["same", "move", "capsules", "payload"]), max_size=25),
)
def test_every_answer_is_a_fresh_querys(edo, seed: int, script: list[str]) -> None:
    """Repeated, moved, re-sensed and payload-toggled queries: each equals a fresh query."""
    rng = np.random.default_rng(seed)
    q = rng.uniform(-1.5, 1.5, 6)
    capsules = _capsules(rng, edo, q)
    carrying = False
    query = DistanceQuery(edo, PAYLOAD)
    query.set_capsules(capsules)
    for action in ["same", *script]:
        if action == "move":
            q = q + rng.normal(0, 0.1, 6)
        elif action == "capsules":
            capsules = _capsules(rng, edo, q, int(rng.integers(1, 4)))
            query.set_capsules(capsules)
        elif action == "payload":
            carrying = not carrying
            query.set_carrying(carrying)
        assert query.distance(q.copy()) == _fresh(edo, q, capsules, carrying)


def test_an_unchanged_query_is_not_recomputed(edo, monkeypatch: pytest.MonkeyPatch) -> None:
    """The same joints (bytes) against the same capsules cost no pinocchio call."""
    import pinocchio as pin

    rng = np.random.default_rng(3)
    q = rng.uniform(-1.0, 1.0, 6)
    query = DistanceQuery(edo, PAYLOAD)
    query.set_capsules(_capsules(rng, edo, q))
    calls = []
    real = pin.computeDistances

    def counted(*args: Any) -> Any:
        calls.append(1)
        return real(*args)

    monkeypatch.setattr(pin, "computeDistances", counted)
    first = query.distance(q)
    assert [query.distance(q.copy()) for _ in range(5)] == [first] * 5
    assert len(calls) == 1
    query.distance(q + 1e-9)  # other joints: a new query
    assert len(calls) == 2
    query.set_carrying(True)
    query.distance(q)
    query.set_carrying(True)  # no change: the answer stays
    query.distance(q)
    assert len(calls) == 3


def test_a_moved_capsule_is_measured_again(edo) -> None:
    """New capsules (a new sensor sample), even at the same joints, give their own distance."""
    q = np.zeros(6)
    query = DistanceQuery(edo)
    near = CapsuleSet(np.array([[0.5, 0.0, 0.0]]), np.array([[0.5, 0.0, 0.3]]), np.array([0.05]))
    far = CapsuleSet(np.array([[0.8, 0.0, 0.0]]), np.array([[0.8, 0.0, 0.3]]), np.array([0.05]))
    query.set_capsules(near)
    d_near = query.distance(q)
    query.set_capsules(far)
    assert query.distance(q) == pytest.approx(d_near + 0.3, abs=1e-9)
    query.set_capsules(near)
    assert query.distance(q) == d_near
