"""Following a sampled trajectory with a path-rate σ ∈ [0, 1]: stops and resumes within limits.

The robot is at reference time τ of the trajectory and advances it at rate σ (σ = 1: as
planned; σ = 0: stopped). Joint velocity and acceleration are then

    qd = qd_ref(τ) σ,      qdd = qdd_ref(τ) σ² + qd_ref(τ) σ̇,

so σ ≤ 1 keeps the velocity within the trajectory's own limits. Each cycle the new rate is
chosen, in discrete form, so that the commanded velocity changes by at most a_max·dt on every
joint; keeping the rate is always admissible (the reference keeps the limits itself), so a stop
decelerates along the path as fast as the limits allow, never faster, and never leaves it.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from paci_cli.kin.retime import SampledTrajectory
from paci_cli.kin.robot import FloatArray

Reference = SampledTrajectory
"""A path the robot follows: times [s] at a fixed step, q [rad], qd [rad/s], qdd [rad/s²]."""


class Command(NamedTuple):
    """One control cycle's joint command: q [rad], qd [rad/s], qdd [rad/s²]."""

    q: FloatArray
    qd: FloatArray
    qdd: FloatArray


class Follower:
    """Tracks a :class:`Reference` at rate σ, within the joint acceleration limits."""

    MARGIN = 0.95
    """Fraction of the acceleration limits a rate change may use (the rest absorbs the
    approximations of one control step)."""

    def __init__(self, reference: Reference, acceleration_limits: FloatArray) -> None:
        self.reference = reference
        self.limits = acceleration_limits * self.MARGIN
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

    def _admissible(self, v0: FloatArray, qd1: FloatArray, dt: float) -> tuple[float, float]:
        """Rates σ1 ∈ [0, 1] whose commanded velocity qd1·σ1 is within a·dt of v0."""
        moving = np.abs(qd1) >= 1e-9
        if not moving.any():
            return 0.0, 1.0
        step = self.limits[moving] * dt
        a = (v0[moving] - step) / qd1[moving]
        b = (v0[moving] + step) / qd1[moving]
        return max(0.0, float(np.max(np.minimum(a, b)))), min(1.0, float(np.min(np.maximum(a, b))))

    def step(self, dt: float, target_sigma: float) -> Command:
        """Advance one control cycle of ``dt`` [s] towards rate ``target_sigma`` (0 or 1).

        The new rate σ1 is the one nearest the target whose commanded velocity
        qd_ref(τ1)·σ1 differs from the current command by at most a_max·dt on every joint.
        """
        if self.done:
            q = self.reference.q[-1]
            self.sigma = 0.0
            self.last = Command(q.copy(), np.zeros_like(q), np.zeros_like(q))
            return self.last
        v0 = self.last.qd
        sigma0 = self.sigma
        if target_sigma == sigma0:
            sigma = sigma0
        elif self.tau == 0.0:  # at rest at the start, where the reference itself is at rest
            sigma = target_sigma
        else:
            _, qd1, _ = self._sample(min(self._duration, self.tau + sigma0 * dt))
            low, high = self._admissible(v0, qd1, dt)
            sigma = sigma0 if low > high else min(max(target_sigma, low), high)
            if target_sigma == 0.0 and sigma <= 1e-9:  # stopped: command exactly zero
                sigma = 0.0
        if sigma0 > 0.0 or sigma > 0.0:
            # at a constant rate (and at the start), exactly rate·dt: at σ = 1 the robot is on
            # the plan's own samples; while the rate changes, by the old rate, which is where
            # the admissible interval was computed
            constant = sigma == sigma0 or self.tau == 0.0
            advance = sigma * dt if constant else sigma0 * dt
            self.tau = min(self._duration, self.tau + advance)
            self._here = self._sample(self.tau)
        self.sigma = sigma
        q, qd, qdd_ref = self._here
        command_qd = qd * sigma
        qdd = qdd_ref * (sigma * sigma) if sigma == sigma0 else (command_qd - v0) / dt
        self.last = Command(q, command_qd, qdd)
        return self.last
