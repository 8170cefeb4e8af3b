"""Time parameterisation with toppra, within joint velocity and acceleration limits.

The path (a densified joint polyline) becomes a cubic spline in the joint-space arc length; TOPP-RA
finds the fastest profile along it that keeps |qd| <= v_max and |qdd| <= a_max, starting and ending
at rest. ``ParametrizeConstAccel`` is used because the default ``ParametrizeSpline`` overshoots the
acceleration limit by 16-19 % between gridpoints (PITFALLS.md). toppra is imported here only,
without the matplotlib and scipy.interpolate it would import (:mod:`paci_cli.kin.toppra_import`);
the spline is :class:`paci_cli.kin.spline.CubicPath`, toppra's ``SplineInterpolator`` exactly.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from paci_cli.kin.robot import FloatArray
from paci_cli.kin.spline import CubicPath
from paci_cli.kin.toppra_import import import_toppra


class SampledTrajectory(NamedTuple):
    """A trajectory sampled at a fixed step; the last sample is at rest on the goal.

    Attributes:
        t: times [s], shape (n,), ``t[k] = k * step``.
        q: positions [rad], shape (n, dof); qd [rad/s]; qdd [rad/s^2].
    """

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


@dataclass(frozen=True, slots=True)
class RetimeOptions:
    """Tunables of :func:`retime_path`.

    Attributes:
        step: sample step of the output [s].
        gridpoints_per_rad: TOPP-RA gridpoints per radian of path length.
        min_gridpoints: lower bound on the number of gridpoints.
        max_gridpoints: upper bound on the number of gridpoints.
        check_rate: rate of the dense limit check of the profile [Hz].
        margin: relative slack kept below the limits after the check [-].
    """

    step: float = 0.01
    gridpoints_per_rad: float = 100.0
    min_gridpoints: int = 40
    max_gridpoints: int = 400
    check_rate: float = 500.0
    margin: float = 1e-3

    def __post_init__(self) -> None:
        if self.step <= 0 or self.gridpoints_per_rad <= 0 or self.min_gridpoints < 2:
            raise ValueError("step and gridpoints_per_rad must be > 0, min_gridpoints >= 2")


class RetimeFailed(Exception):
    """TOPP-RA found no feasible parameterisation (it returned None)."""


def hold(q: FloatArray, duration: float, step: float) -> SampledTrajectory:
    """A trajectory that stays at ``q`` for ``duration`` [s] (at least one sample)."""
    n = max(1, math.ceil(duration / step - 1e-9) + 1)
    t: FloatArray = np.arange(n, dtype=np.float64) * step
    qs = np.repeat(q[None, :], n, axis=0)
    zeros = np.zeros_like(qs)
    return SampledTrajectory(t, qs, zeros, zeros.copy())


@functools.lru_cache(maxsize=32)
def _constraints_cached(v: bytes, a: bytes) -> tuple[object, object]:
    constraint = import_toppra().constraint
    vel = np.frombuffer(v)
    acc = np.frombuffer(a)
    return (
        constraint.JointVelocityConstraint(np.stack([-vel, vel], axis=1)),
        constraint.JointAccelerationConstraint(np.stack([-acc, acc], axis=1)),
    )


def _constraints(velocity: FloatArray, acceleration: FloatArray) -> tuple[object, object]:
    """Constraint objects, built once per limit vector (their constructors are slow)."""
    return _constraints_cached(
        np.ascontiguousarray(velocity, dtype=float).tobytes(),
        np.ascontiguousarray(acceleration, dtype=float).tobytes(),
    )


class _ConstAccelProfile:
    """Path position s(t) with constant path acceleration between gridpoints.

    The same profile as toppra's ``ParametrizeConstAccel``, evaluated vectorised (toppra's
    evaluates point by point in Python).
    """

    def __init__(self, gridpoints: FloatArray, sd: FloatArray) -> None:
        ds = np.diff(gridpoints)
        self.s = gridpoints
        self.sd = sd
        self.u = (sd[1:] ** 2 - sd[:-1] ** 2) / (2.0 * ds)
        self.t = np.concatenate([[0.0], np.cumsum(2.0 * ds / (sd[:-1] + sd[1:]))])

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    def evaluate(
        self, spline: CubicPath, times: FloatArray, positions: bool = True
    ) -> tuple[FloatArray | None, FloatArray, FloatArray]:
        """q, qd, qdd at ``times`` [s] (q is None without ``positions``: a limit check)."""
        i = np.clip(np.searchsorted(self.t, times, side="right") - 1, 0, len(self.u) - 1)
        tau = times - self.t[i]
        s = np.minimum(self.s[i] + self.sd[i] * tau + 0.5 * self.u[i] * tau * tau, self.s[-1])
        v = np.maximum(self.sd[i] + self.u[i] * tau, 0.0)
        u = self.u[i]
        q: FloatArray | None
        if positions:
            q, q_s, q_ss = spline.orders(s, (0, 1, 2))
        else:
            q = None
            q_s, q_ss = spline.orders(s, (1, 2))
        return q, q_s * v[:, None], q_ss * (v * v)[:, None] + q_s * u[:, None]

    def limit_ratios(
        self, spline: CubicPath, times: FloatArray, velocity: FloatArray, acceleration: FloatArray
    ) -> tuple[float, float]:
        """Largest |qd| / velocity and |qdd| / acceleration at ``times`` [-].

        The numbers of :meth:`evaluate` (each element by the same operations), laid out joint
        by joint and computed in place.
        """
        i = np.clip(np.searchsorted(self.t, times, side="right") - 1, 0, len(self.u) - 1)
        tau = times - self.t[i]
        sd, u = self.sd[i], self.u[i]
        s = np.minimum(self.s[i] + sd * tau + 0.5 * u * tau * tau, self.s[-1])
        v = np.maximum(sd + u * tau, 0.0)
        q_s, q_ss = spline.orders_by_joint(s, (1, 2))  # (dof, m)
        qdd = q_ss * (v * v)
        qdd += q_s * u
        qd = q_s
        qd *= v
        np.abs(qd, out=qd)
        qd /= np.asarray(velocity, dtype=float)[:, None]
        np.abs(qdd, out=qdd)
        qdd /= np.asarray(acceleration, dtype=float)[:, None]
        return float(qd.max()), float(qdd.max())


def _rest_to_rest_velocities(
    constraints: tuple[object, object], spline: object, gridpoints: FloatArray
) -> FloatArray | None:
    """Path velocities sd [1/s] at the gridpoints, at rest at both ends (None: infeasible).

    What ``toppra.algorithm.TOPPRA(..., solver_wrapper="seidel").compute_parameterization(0,
    0)`` computes, call for call on the same seidel solver and with the same arithmetic (so
    the same numbers), without its per-stage Python bookkeeping: the backward pass builds the
    controllable sets K, the forward pass takes the largest controllable velocity at each
    stage.
    """
    import_toppra()
    from toppra.constants import MAX_TRIES, SMALL, TINY
    from toppra.solverwrapper.cy_seidel_solverwrapper import seidelWrapper

    solver = seidelWrapper(list(constraints), spline, gridpoints, solve_lp1d=True)
    solve = solver.solve_stagewise_optim
    stages = len(gridpoints) - 1
    nan = float("nan")
    # the controllable sets as Python floats (the solver returns the same doubles either way)
    lows = [0.0] * (stages + 1)  # rest at the end: K[N] = [0, 0]
    highs = [0.0] * (stages + 1)
    upper = np.array([1e-9, -1.0])
    lower = -upper
    solver.setup_solver()
    low, high = 0.0, 0.0
    for i in range(stages - 1, -1, -1):
        x_upper = float(solve(i, None, upper, nan, nan, low, high)[1])
        x_lower = float(solve(i, None, lower, nan, nan, low, high)[1])
        if x_lower != x_lower or x_upper != x_upper:  # NaN: not controllable
            return None
        low, high = (0.0 if x_lower < 0 else x_lower), x_upper  # as toppra clamps K
        lows[i], highs[i] = low, high
    solver.close_solver()
    if lows[0] > SMALL or highs[0] + SMALL < 0.0:
        return None  # at rest at the start is not controllable
    deltas = solver.get_deltas().tolist()
    xs = [0.0] * (stages + 1)
    direction = np.array([0.0, -1.0])
    solver.setup_solver()
    i = tries = 0
    x = 0.0
    while i < stages:
        direction[0] = -2 * deltas[i]
        k_low, k_high = lows[i + 1], highs[i + 1]
        u = float(solve(i, None, direction, x, x, k_low, k_high)[0])
        if u != u:  # NaN: numerically just infeasible; retry slightly slower (as toppra)
            if tries >= MAX_TRIES:
                return None
            x = max(x - TINY, 0.999 * x)
            xs[i] = x
            tries += 1
            continue
        tries = 0
        x_next = x + 2 * deltas[i] * u
        x_next = max(x_next - TINY, 0.9999 * x_next)
        x = min(k_high, max(k_low, x_next))
        i += 1
        xs[i] = x
    solver.close_solver()
    sd: FloatArray = np.sqrt(np.array(xs))
    return sd


def _gridpoint_count(length: float, options: RetimeOptions) -> int:
    return int(
        np.clip(length * options.gridpoints_per_rad, options.min_gridpoints, options.max_gridpoints)
    )


def retime_gridpoints(path: FloatArray, options: RetimeOptions | None = None) -> int:
    """TOPP-RA gridpoints :func:`retime_path` uses for ``path`` (0 for a path at one point)."""
    options = options or RetimeOptions()
    length = float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))
    return 0 if length <= 1e-9 else _gridpoint_count(length, options)


def retime_path(
    path: FloatArray,
    velocity_limits: FloatArray,
    acceleration_limits: FloatArray,
    options: RetimeOptions | None = None,
) -> SampledTrajectory:
    """Time-parameterise a joint path within the limits and sample it at ``options.step``.

    Args:
        path: waypoints (n, dof) [rad], already densified.
        velocity_limits: per joint [rad/s] (scaling already applied).
        acceleration_limits: per joint [rad/s^2] (scaling already applied).
        options: tunables.

    Raises:
        RetimeFailed: TOPP-RA failed.
    """
    options = options or RetimeOptions()
    steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
    keep = np.concatenate([[True], steps > 1e-9])
    path = path[keep]
    if len(path) < 2:
        return hold(path[0], 0.0, options.step)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    spline = CubicPath(s, path)  # toppra.SplineInterpolator(s, path), bit for bit
    count = _gridpoint_count(float(s[-1]), options)
    gridpoints = np.linspace(0.0, s[-1], count)
    gridpoints[-1] = spline.path_interval[1]
    sd = _rest_to_rest_velocities(
        _constraints(velocity_limits, acceleration_limits), spline, gridpoints
    )
    if sd is None or np.any(np.isnan(sd)):
        raise RetimeFailed("TOPP-RA found no feasible time parameterisation")
    profile = _ConstAccelProfile(gridpoints, np.maximum(sd, 0.0))
    raw_duration = profile.duration
    # TOPP-RA enforces the limits at the gridpoints only; between them the spline's curvature
    # can push the acceleration a few percent over. Measure densely and slow the whole profile
    # down uniformly by k: velocities scale by 1/k, accelerations by 1/k^2.
    dense = np.linspace(0.0, raw_duration, max(2, int(raw_duration * options.check_rate)))
    ratio_v, ratio_a = profile.limit_ratios(spline, dense, velocity_limits, acceleration_limits)
    k = max(1.0, ratio_v, math.sqrt(ratio_a)) * (1.0 + options.margin)
    duration = raw_duration * k
    n = math.ceil(duration / options.step - 1e-9) + 1
    t: FloatArray = np.arange(n, dtype=np.float64) * options.step
    q, qd, qdd = profile.evaluate(spline, np.minimum(t, duration) / k)
    assert q is not None
    qd /= k
    qdd /= k * k
    after = t >= duration
    q[after] = path[-1]
    qd[after] = 0.0
    qdd[after] = 0.0
    q[0] = path[0]
    qd[0] = 0.0
    return SampledTrajectory(t, q, qd, qdd)
