"""The cubic spline TOPP-RA retimes along: scipy's not-a-knot ``CubicSpline``, bit for bit.

``toppra.SplineInterpolator`` is ``scipy.interpolate.CubicSpline`` with its first and second
derivatives. Importing ``scipy.interpolate`` costs about 0.25 s of CPU beyond ``scipy.linalg``
(a fifth of a cold ``paci compile``), for the one banded solve a spline needs. :class:`CubicPath`
does what CubicSpline, ``PPoly.derivative`` and ``PPoly.__call__`` do, with the same floating
point operations in the same order and the same LAPACK solve, so it gives the same numbers
(tests/kin/test_spline.py compares them bit for bit), and it is the path object toppra's
constraints and solver evaluate (``path(s, order)``, ``dof``, ``path_interval``).

The tridiagonal solve is LAPACK's ``dgtsv`` from scipy's own extension module, called as
``scipy.linalg.solve_banded`` calls it; the module is loaded without importing the
``scipy.linalg`` package (about 0.1 s of a cold compile, most of it imports paci never uses).
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import sys
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from paci_cli.kin.robot import FloatArray

IntArray = npt.NDArray[np.intp]

_FLAPACK = "scipy.linalg._flapack"
_LOCK = threading.Lock()
_GTSV: list[Callable[..., Any]] = []


def _load_gtsv() -> Callable[..., Any]:
    """The ``dgtsv`` of scipy, from its extension file while ``scipy.linalg`` is not loaded."""
    if "scipy.linalg" not in sys.modules:
        import scipy

        folder = Path(scipy.__path__[0]) / "linalg"
        for suffix in importlib.machinery.EXTENSION_SUFFIXES:
            path = folder / f"_flapack{suffix}"
            if not path.is_file():
                continue
            loader = importlib.machinery.ExtensionFileLoader(_FLAPACK, str(path))
            spec = importlib.util.spec_from_file_location(_FLAPACK, path, loader=loader)
            if spec is None:
                break
            try:
                module = importlib.util.module_from_spec(spec)
                loader.exec_module(module)
                gtsv = module.dgtsv
            except (ImportError, AttributeError):  # another scipy layout: the package itself
                break
            finally:  # not left registered: scipy.linalg binds its own copy when imported
                sys.modules.pop(_FLAPACK, None)
            return gtsv  # type: ignore[no-any-return]
    from scipy.linalg import lapack

    return lapack.dgtsv  # type: ignore[no-any-return]


def _gtsv() -> Callable[..., Any]:
    """LAPACK ``dgtsv`` (the routine ``solve_banded((1, 1), ...)`` runs), loaded once."""
    if not _GTSV:
        with _LOCK:
            if not _GTSV:
                _GTSV.append(_load_gtsv())
    return _GTSV[0]


def _slopes(x: FloatArray, y: FloatArray) -> FloatArray:
    """First derivatives at the knots of the not-a-knot cubic spline (scipy's system)."""
    n = len(x)
    dx = np.diff(x)
    dxr = dx.reshape([dx.shape[0]] + [1] * (y.ndim - 1))
    slope = np.diff(y, axis=0) / dxr
    if n == 3:  # both conditions are the same: the parabola through the points
        a = np.zeros((3, 3))
        b = np.empty((3, *y.shape[1:]), dtype=y.dtype)
        a[0, 0] = 1
        a[0, 1] = 1
        a[1, 0] = dx[1]
        a[1, 1] = 2 * (dx[0] + dx[1])
        a[1, 2] = dx[0]
        a[2, 1] = 1
        a[2, 2] = 1
        b[0] = 2 * slope[0]
        b[1] = 3 * (dxr[0] * slope[1] + dxr[1] * slope[0])
        b[2] = 2 * slope[1]
        from scipy.linalg import solve  # rare (three waypoints): scipy.linalg itself

        m = b.shape[0]
        solved = solve(a, b.reshape(m, -1), overwrite_a=True, overwrite_b=True, check_finite=False)
        return np.asarray(solved, dtype=np.float64).reshape(b.shape)
    a = np.zeros((3, n))  # banded: upper, diagonal, lower
    b = np.empty((n, *y.shape[1:]), dtype=y.dtype)
    a[1, 1:-1] = 2 * (dx[:-1] + dx[1:])
    a[0, 2:] = dx[:-1]
    a[-1, :-2] = dx[1:]
    b[1:-1] = 3 * (dxr[1:] * slope[:-1] + dxr[:-1] * slope[1:])
    if n == 2:  # a line: the first derivative at both ends is its slope
        a[1, 0] = 1
        a[0, 1] = 0
        b[0] = slope[0]
        a[1, -1] = 1
        a[-1, -2] = 0
        b[-1] = slope[0]
    else:
        a[1, 0] = dx[1]
        a[0, 1] = x[2] - x[0]
        d = x[2] - x[0]
        b[0] = ((dxr[0] + 2 * d) * dxr[1] * slope[0] + dxr[0] ** 2 * slope[1]) / d
        a[1, -1] = dx[-2]
        a[-1, -2] = x[-1] - x[-3]
        d = x[-1] - x[-3]
        b[-1] = (dxr[-1] ** 2 * slope[-2] + (2 * d + dxr[-1]) * dxr[-2] * slope[-1]) / d
    m = b.shape[0]
    # solve_banded((1, 1), a, b, overwrite_ab=True, overwrite_b=True, check_finite=False)
    _, _, _, solved, info = _gtsv()(a[2, :-1], a[1, :], a[0, 1:], b.reshape(m, -1), 1, 1, 1, 1)
    if info != 0:
        raise np.linalg.LinAlgError("singular matrix in the spline's tridiagonal system")
    return np.asarray(solved, dtype=np.float64).reshape(b.shape)


class CubicPath:
    """A joint path through waypoints at path positions ``s``: q(s), q'(s), q''(s).

    Args:
        s: strictly increasing path positions, at least two [rad of arc length].
        waypoints: configurations at them, shape (len(s), dof) [rad].
    """

    def __init__(self, s: FloatArray, waypoints: FloatArray) -> None:
        x = np.asarray(s, dtype=np.float64)
        y = np.asarray(waypoints, dtype=np.float64)
        if x.ndim != 1 or len(x) < 2 or y.ndim != 2 or len(y) != len(x):
            raise ValueError("a path needs at least two positions and one waypoint for each")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y)) and np.all(np.diff(x) > 0)):
            raise ValueError("path positions must be finite and strictly increasing")
        dydx = _slopes(x, y)
        dx = np.diff(x)
        dxr = dx.reshape((dx.shape[0], 1))
        slope = np.diff(y, axis=0) / dxr
        t = (dydx[:-1, ...] + dydx[1:, ...] - 2 * slope) / dxr
        cubic = np.stack((t / dxr, (slope - dydx[:-1, ...]) / dxr - t, dydx[:-1, ...], y[:-1, ...]))
        # PPoly.derivative: drop the constant term, multiply by the rising factorials
        first = cubic[:-1, :].copy()
        first *= np.array([3.0, 2.0, 1.0])[:, None, None]
        second = first[:-1, :].copy()
        second *= np.array([2.0, 1.0])[:, None, None]
        self._x = x
        # laid out (terms, dof, intervals): evaluation runs along the positions
        self._coefficients = tuple(
            np.ascontiguousarray(c.transpose(0, 2, 1)) for c in (cubic, first, second)
        )
        self._waypoints = y

    @property
    def dof(self) -> int:
        """Joints of the path."""
        return int(self._waypoints.shape[1])

    @property
    def path_interval(self) -> FloatArray:
        """First and last path position."""
        return np.array([self._x[0], self._x[-1]])

    @property
    def waypoints(self) -> FloatArray:
        """The configurations the path passes through, shape (n, dof) [rad]."""
        return self._waypoints

    def __call__(self, positions: FloatArray | float, order: int = 0) -> FloatArray:
        """The path at ``positions``: q (order 0), dq/ds (1) or d2q/ds2 (2), shape (m, dof).

        As ``PPoly.__call__``: the interval closed on the left (the last one on both sides),
        extrapolated beyond the ends, the local polynomial summed from its constant term.
        """
        c = self._coefficients[order]  # (terms, dof, intervals)
        xs = np.asarray(positions, dtype=np.float64).ravel()
        interval, powers = self._locate(xs, c.shape[0] - 1)
        out = self._sum(c, interval, powers)
        if np.ndim(positions) == 0:
            return np.asarray(out[0])
        return out.reshape((*np.shape(positions), c.shape[1]))

    def orders(self, positions: FloatArray, orders: tuple[int, ...]) -> list[FloatArray]:
        """``[self(positions, o) for o in orders]`` for 1-d ``positions``, located once.

        The same numbers as separate calls: each order sums the same powers of the same
        local positions.
        """
        xs = np.asarray(positions, dtype=np.float64).ravel()
        highest = max(self._coefficients[o].shape[0] for o in orders) - 1
        interval, powers = self._locate(xs, highest)
        return [self._sum(self._coefficients[o], interval, powers) for o in orders]

    def orders_by_joint(self, positions: FloatArray, orders: tuple[int, ...]) -> list[FloatArray]:
        """:meth:`orders` laid out (dof, m): the same numbers, without the transposed copies."""
        xs = np.asarray(positions, dtype=np.float64).ravel()
        highest = max(self._coefficients[o].shape[0] for o in orders) - 1
        interval, powers = self._locate(xs, highest)
        return [self._sum_by_joint(self._coefficients[o], interval, powers) for o in orders]

    def _locate(self, xs: FloatArray, degree: int) -> tuple[IntArray, list[FloatArray]]:
        """Interval of each position and its local position's powers 1..``degree``."""
        interval = np.searchsorted(self._x, xs, side="right") - 1
        np.clip(interval, 0, len(self._x) - 2, out=interval)
        local = xs - self._x[interval]
        powers = [local]
        for _ in range(1, degree):
            powers.append(powers[-1] * local)
        return interval, powers

    @staticmethod
    def _sum(c: FloatArray, interval: IntArray, powers: list[FloatArray]) -> FloatArray:
        """The local polynomials of coefficients ``c`` at the located positions, (m, dof)."""
        return np.ascontiguousarray(CubicPath._sum_by_joint(c, interval, powers).T)

    @staticmethod
    def _sum_by_joint(c: FloatArray, interval: IntArray, powers: list[FloatArray]) -> FloatArray:
        """:meth:`_sum` laid out (dof, m)."""
        terms = c.shape[0]
        local_c = np.take(c, interval, axis=2)  # (terms, dof, m)
        out: FloatArray = local_c[terms - 1] + 0.0  # as PPoly sums from 0 (-0.0 becomes 0.0)
        for k in range(1, terms):
            out += local_c[terms - 1 - k] * powers[k - 1]
        return out
