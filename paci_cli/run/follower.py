"""Following a sampled trajectory with a path-rate σ ∈ [0, 1]: stops and resumes within limits.

The robot is at reference time τ of the trajectory and advances it at rate σ (σ = 1: as
planned; σ = 0: stopped). Joint velocity and acceleration are then

    qd = qd_ref(τ) σ,      qdd = qdd_ref(τ) σ² + qd_ref(τ) σ̇,

so σ ≤ 1 keeps the velocity within the trajectory's own limits, and σ̇ is chosen each cycle
inside the interval that keeps |qdd| ≤ a_max for every joint. σ̇ = 0 is always inside it
(|qdd_ref σ²| ≤ |qdd_ref| ≤ a_max), so the interval is never empty: a stop decelerates along
the path as fast as the limits allow, never faster, and never leaves the path.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from paci_cli.kin.robot import FloatArray


class Reference(NamedTuple):
    """A sampled trajectory: times [s] (fixed step), q [rad], qd [rad/s], qdd [rad/s²]."""

    t: FloatArray
    q: FloatArray
    qd: FloatArray
    qdd: FloatArray

    @property
    def duration(self) -> float:
        """Time of the last sample [s]."""
        return float(self.t[-1])

    @property
    def step(self) -> float:
        """Sample step [s] (1 for a single sample)."""
        return float(self.t[1] - self.t[0]) if len(self.t) > 1 else 1.0


class Command(NamedTuple):
    """One control cycle's joint command: q [rad], qd [rad/s], qdd [rad/s²]."""

    q: FloatArray
    qd: FloatArray
    qdd: FloatArray


class Follower:
    """Tracks a :class:`Reference` at rate σ, within the joint acceleration limits."""

    def __init__(self, reference: Reference, acceleration_limits: FloatArray) -> None:
        self.reference = reference
        self.limits = acceleration_limits
        self.tau = 0.0
        self.sigma = 0.0
        self._duration = reference.duration
        self._step = reference.step
        self._inverse_step = 1.0 / self._step
        self._n = len(reference.t)
        self._q, self._qd, self._qdd = reference.q, reference.qd, reference.qdd
        self._here = (reference.q[0], reference.qd[0], reference.qdd[0])
        self.last = Command(
            reference.q[0].copy(), np.zeros_like(reference.q[0]), np.zeros_like(reference.q[0])
        )

    @property
    def done(self) -> bool:
        """True when the end of the reference is reached (the robot is then at rest)."""
        return self.tau >= self._duration - 1e-12

    @property
    def stopped(self) -> bool:
        """True when the robot does not move (σ = 0, or at the end)."""
        return self.sigma <= 1e-9 or self.done

    def progress(self) -> float:
        """Fraction of the reference done [0, 1]."""
        duration = self.reference.duration
        return 1.0 if duration <= 0 else min(1.0, self.tau / duration)

    def _sample(self, tau: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        q_, qd_, qdd_ = self._q, self._qd, self._qdd
        if self._n == 1 or tau <= 0:
            return q_[0], qd_[0], qdd_[0]
        if tau >= self._duration:
            return q_[-1], qd_[-1], qdd_[-1]
        x = tau * self._inverse_step
        i = int(x + 0.5)
        if -1e-9 < x - i < 1e-9:  # on a sample (the common case: full speed at the plan's step)
            return q_[i], qd_[i], qdd_[i]
        h = self._step
        i = min(int(x), self._n - 2)
        s = x - i
        ref = self.reference
        # cubic Hermite on q with the sampled velocities: C1, exact at the samples
        h00 = 2 * s**3 - 3 * s**2 + 1
        h10 = s**3 - 2 * s**2 + s
        h01 = -2 * s**3 + 3 * s**2
        h11 = s**3 - s**2
        q = h00 * ref.q[i] + h10 * h * ref.qd[i] + h01 * ref.q[i + 1] + h11 * h * ref.qd[i + 1]
        qd = ref.qd[i] + s * (ref.qd[i + 1] - ref.qd[i])
        qdd = ref.qdd[i] + s * (ref.qdd[i + 1] - ref.qdd[i])
        return q, qd, qdd

    def rate_bounds(self) -> tuple[float, float]:
        """Admissible σ̇ [1/s] now: every joint's |qdd_ref σ² + qd_ref σ̇| ≤ a_max."""
        _, qd, qdd = self._here
        moving = np.abs(qd) >= 1e-9
        if not moving.any():
            return -np.inf, np.inf
        base = qdd[moving] * self.sigma**2
        v = qd[moving]
        a = (-self.limits[moving] - base) / v
        b = (self.limits[moving] - base) / v
        low = float(np.max(np.minimum(a, b)))
        high = float(np.min(np.maximum(a, b)))
        return min(low, 0.0), max(high, 0.0)

    def step(self, dt: float, target_sigma: float) -> Command:
        """Advance one control cycle of ``dt`` [s] towards rate ``target_sigma`` (0 or 1)."""
        if self.done:
            q = self.reference.q[-1]
            self.sigma = 0.0
            self.last = Command(q.copy(), np.zeros_like(q), np.zeros_like(q))
            return self.last
        _, qd0, qdd0 = self._here
        if target_sigma == self.sigma:
            rate = 0.0
        else:
            low, high = self.rate_bounds()
            rate = min(max((target_sigma - self.sigma) / dt, low), high)
        sigma = min(1.0, max(0.0, self.sigma + rate * dt))
        rate = (sigma - self.sigma) / dt
        qdd = qdd0 * (self.sigma * self.sigma) + qd0 * rate
        if self.sigma > 0.0 or sigma > 0.0:
            # explicit in the new rate: at σ = 1 the robot is exactly on the plan's samples
            self.tau = min(self._duration, self.tau + sigma * dt)
            self._here = self._sample(self.tau)
        self.sigma = sigma
        q, qd, _ = self._here
        self.last = Command(q, qd * sigma, qdd)
        return self.last
