"""Following a sampled trajectory at a path rate σ ∈ [0, 1]: stops and resumes within limits.

The robot is at reference time τ of the trajectory; each control cycle of length dt it advances
the reference by Δ = σ·dt (σ = 1: as planned; σ = 0: stopped) and the drive is commanded the
position q(τ + Δ). A drive sees its commands as positions, so the limits are kept on their
finite differences: the commanded velocity of a cycle is v_k = (q_k − q_{k−1}) / dt and its
acceleration (v_k − v_{k−1}) / dt. Each cycle Δ is the value nearest the controller's target
whose acceleration stays within the joint limits on every joint. Keeping the rate is admissible
wherever the reference keeps the limits itself, so a stop decelerates along the path as fast as
the limits allow — also one that begins while the path still accelerates — never faster, and
never leaves the path. At σ = 1 on the plan's samples the commands are exactly those samples.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from paci_cli.kin.retime import SampledTrajectory
from paci_cli.kin.robot import FloatArray

Reference = SampledTrajectory
"""A path the robot follows: times [s] at a fixed step, q [rad], qd [rad/s], qdd [rad/s²]."""

BISECTIONS = 12
"""Halvings of the search for the admissible advance nearest the target (dt / 4096)."""


_Differences = tuple[float, FloatArray, FloatArray]
"""(dt [s], the samples' velocities v_k [rad/s], their accelerations [rad/s²]) at that dt."""

_PREPARED: dict[int, tuple[Reference, list[list[float]], _Differences]] = {}


def _differences(q: FloatArray, dt: float) -> _Differences:
    """The finite differences of consecutive samples ``q`` at ``dt`` [s], vectorised."""
    v = np.zeros_like(q)
    v[1:] = (q[1:] - q[:-1]) / dt
    a = np.zeros_like(q)
    a[2:] = (v[2:] - v[1:-1]) / dt
    return dt, v, a


def prepare(reference: Reference, dt: float) -> None:
    """Make the tables a :class:`Follower` of ``reference`` builds on first use, ahead.

    The same numbers (the positions as Python floats, the finite differences at ``dt`` [s]),
    made before the loop starts instead of in the cycles after a segment starts. The cache
    keeps the reference alive beside its tables, so an id is never reused while it exists.
    """
    if len(_PREPARED) > 4096:
        _PREPARED.clear()
    _PREPARED[id(reference)] = (reference, reference.q.tolist(), _differences(reference.q, dt))


class Command(NamedTuple):
    """One control cycle's joint command: q [rad], qd [rad/s], qdd [rad/s²].

    ``qd`` and ``qdd`` are the finite differences of the commanded positions, as a drive
    receiving ``q`` every cycle sees them.
    """

    q: FloatArray
    qd: FloatArray
    qdd: FloatArray


class Follower:
    """Tracks a :class:`Reference` at rate σ, within the joint acceleration limits.

    Args:
        reference: the trajectory to follow (it starts where the robot is).
        acceleration_limits: the drive's limits [rad/s²], per joint.
        initial: the last command the drive received (default: at rest at the reference's
            start), so that the first cycles keep the limits relative to it.
    """

    MARGIN = 0.999
    """Fraction of the acceleration limits a change of rate may use (rounding of telemetry)."""

    def __init__(
        self,
        reference: Reference,
        acceleration_limits: FloatArray,
        initial: Command | None = None,
    ) -> None:
        self.reference = reference
        self.limits = acceleration_limits * self.MARGIN
        self.tau = 0.0
        self.sigma = 0.0
        self._advance = 0.0
        self._duration = reference.duration
        self._step = reference.step
        self._inverse_step = 1.0 / self._step
        self._n = len(reference.t)
        self._index: int | None = 0
        """Sample index of τ while τ is on a sample, else None."""
        self._q = reference.q
        self._row: int | None = None
        """Sample index whose position the last command holds (a full-speed step), else None."""
        self._row_velocity = False
        """True when the last command's velocity is also the samples' own difference there."""
        self._differences: _Differences | None = None
        self._rows: list[list[float]] | None = None
        """The reference's positions as Python floats (for :meth:`_fits`), made on first use."""
        prepared = _PREPARED.get(id(reference))
        if prepared is not None and prepared[0] is reference:
            _, self._rows, self._differences = prepared
        self._limit_list: list[float] = self.limits.tolist()
        self._last_lists: tuple[list[float], list[float], list[float]] = ([], [], [])
        self.still = False
        """True when the last step held a robot at rest that was at rest already: another
        step at rate 0 gives the same command again (the segment may then skip it)."""
        if initial is None:
            start = reference.q[0].copy()
            initial = Command(start, np.zeros_like(start), np.zeros_like(start))
        self.last = initial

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
        duration = self._duration
        return 1.0 if duration <= 0 else min(1.0, self.tau / duration)

    def position(self, tau: float) -> FloatArray:
        """The reference's position at time ``tau`` [rad], linear between samples.

        Linear interpolation keeps the bound of the samples' own finite differences: sampled at
        any constant offset from the plan's grid, the second differences are convex
        combinations of the plan's, so a stop that resumes off the grid keeps the limits as
        the plan does (a cubic would overshoot them between samples).
        """
        q_ = self._q
        if self._n == 1 or tau <= 0:
            return q_[0]  # type: ignore[no-any-return]
        if tau >= self._duration:
            return q_[-1]  # type: ignore[no-any-return]
        x = tau * self._inverse_step
        i = int(x + 0.5)
        if -1e-9 < x - i < 1e-9:
            return q_[i]  # type: ignore[no-any-return]
        i = min(int(x), self._n - 2)
        s = x - i
        return q_[i] + s * (q_[i + 1] - q_[i])  # type: ignore[no-any-return]

    def _excess(self, advance: float, dt: float) -> tuple[float, FloatArray]:
        """(largest |Δv| / (a·dt) over the joints, the position) for an advance Δ [s]."""
        q = self.position(min(self._duration, self.tau + advance))
        v = (q - self.last.q) / dt
        return float(np.max(np.abs(v - self.last.qd) / (self.limits * dt))), q

    def _fits(self, advance: float, dt: float) -> bool:
        """True when an advance Δ [s] keeps every joint's acceleration within the limits.

        The same arithmetic as :meth:`_excess` (and :meth:`position`) on Python floats, one
        joint at a time: IEEE operations on doubles give the same bits as numpy's, and only
        the comparison with 1 is needed, so the first joint over the limit ends the test.
        """
        rows = self._rows
        if rows is None:
            rows = self._rows = self._q.tolist()
        last_q, last_qd, scaled = self._last_lists
        duration = self._duration
        tau = min(duration, self.tau + advance)
        if self._n == 1 or tau <= 0:
            row = rows[0]
        elif tau >= duration:
            row = rows[-1]
        else:
            x = tau * self._inverse_step
            i = int(x + 0.5)
            if -1e-9 < x - i < 1e-9:
                row = rows[i]
            else:
                i = min(int(x), self._n - 2)
                s = x - i
                # position(): q_i + s (q_{i+1} - q_i), joint by joint
                for a, b, lq, lqd, limit in zip(
                    rows[i], rows[i + 1], last_q, last_qd, scaled, strict=True
                ):
                    if not abs((a + s * (b - a) - lq) / dt - lqd) / limit <= 1.0:
                        return False
                return True
        for q, lq, lqd, limit in zip(row, last_q, last_qd, scaled, strict=True):
            if not abs((q - lq) / dt - lqd) / limit <= 1.0:
                return False
        return True

    def _choose(self, target: float, dt: float) -> tuple[float, FloatArray]:
        """The admissible advance nearest ``target`` [s] and the position it reaches."""
        last = self.last
        scaled = [limit * dt for limit in self._limit_list]  # self.limits * dt, joint by joint
        self._last_lists = (last.q.tolist(), last.qd.tolist(), scaled)
        duration = self._duration
        if self._fits(target, dt):
            return target, self.position(min(duration, self.tau + target))
        low = self._advance
        if not self._fits(low, dt):  # keeping the rate is not admissible (rare): least excess
            candidates = [low + (target - low) * k / 8 for k in range(9)]
            scored = [(*self._excess(c, dt), c) for c in candidates]
            best = min(scored, key=lambda s: s[0])
            return best[2], best[1]
        high = target
        for _ in range(BISECTIONS):
            middle = 0.5 * (low + high)
            if self._fits(middle, dt):
                low = middle
            else:
                high = middle
        return low, self.position(min(duration, self.tau + low))

    def step(self, dt: float, target_sigma: float) -> Command:
        """Advance one control cycle of ``dt`` [s] towards rate ``target_sigma`` ∈ [0, 1]."""
        previous = self.last
        self.still = False
        if self.tau >= self._duration - 1e-12:  # done
            q = self._q[-1]
            self.sigma = 0.0
            self._advance = 0.0
            self.still = not previous.qd.any()  # then the next step gives this one's numbers
            v = np.zeros_like(q)
            self.last = Command(q.copy(), v, (v - previous.qd) / dt)
            return self.last
        # min(1.0, max(0.0, σ)): the same value (NaN and -0.0 give +0.0), fewer calls
        if 0.0 < target_sigma <= 1.0:
            target = target_sigma * dt
        else:
            target = (1.0 if target_sigma > 1.0 else 0.0) * dt
        index = self._index
        on_samples = index is not None and abs(self._step - dt) < 1e-12
        if on_samples and target == dt and abs(self._advance - dt) < 1e-12:
            # full speed on the plan's own samples: the plan keeps the limits itself
            advance = dt
            row = index
            index = index + 1 if index + 1 < self._n - 1 else self._n - 1  # type: ignore[operator]
            q = self._q[index]
            self.tau = index * self._step
            if row == self._row and index == row + 1:  # type: ignore[operator]
                return self._sample_step(index, dt, previous)
            self._row, self._row_velocity = index, False
            self._index = index
            self._advance = advance
            self.sigma = 1.0
            v = (q - previous.q) / dt
            self.last = Command(q, v, (v - previous.qd) / dt)
            return self.last
        elif target == self._advance == 0.0 and not previous.qd.any():
            advance, q = 0.0, previous.q  # at rest and staying so
            self.still = True  # v = (q - q) / dt = +0, a = (0 - ±0) / dt = +0: a fixed point
        else:
            advance, q = self._choose(target, dt)
            self.tau = min(self._duration, self.tau + advance)
            x = self.tau * self._inverse_step
            nearest = int(x + 0.5)
            index = nearest if abs(x - nearest) < 1e-9 else None
            if index is not None:
                self.tau = index * self._step
        self._row, self._row_velocity = None, False
        self._index = index
        self._advance = advance
        self.sigma = advance / dt
        v = (q - previous.q) / dt
        self.last = Command(q, v, (v - previous.qd) / dt)
        return self.last

    def _sample_step(self, index: int, dt: float, previous: Command) -> Command:
        """A full-speed step from sample ``index - 1`` to ``index`` (the common cycle).

        The finite differences of consecutive samples are computed once per reference,
        vectorised (element by element the same arithmetic, so the same bits as one by one).
        """
        differences = self._differences
        if differences is None or differences[0] != dt:
            differences = self._differences = _differences(self._q, dt)
        _, velocities, accelerations = differences
        v = velocities[index]
        a = accelerations[index] if self._row_velocity else (v - previous.qd) / dt
        self._row, self._row_velocity = index, True
        self._index = index
        self._advance = dt
        self.sigma = 1.0
        self.last = Command(self._q[index], v, a)
        return self.last
