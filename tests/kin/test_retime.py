"""Retiming: the lean TOPP-RA driver computes toppra's numbers; densify; toppra without matplotlib."""

from __future__ import annotations

import itertools
import math
import subprocess
import sys

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.kin.planning import densify
from paci_cli.kin.retime import (
    RetimeOptions,
    _constraints,
    _gridpoint_count,
    _rest_to_rest_velocities,
)
from paci_cli.kin.toppra_import import import_toppra
from tests.conftest import ROOT

V = np.array([0.4, 0.4, 0.4, 0.59, 0.59, 0.59])
A = np.array([0.8, 0.8, 0.8, 1.17, 1.17, 1.17])


def _random_path(seed: int, points: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return densify(np.cumsum(rng.normal(0.0, 0.4, (points, 6)), axis=0), 0.05)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), points=st.integers(2, 6), scale=st.floats(0.05, 1.0))
def test_the_driver_gives_toppras_velocities_bit_for_bit(seed, points, scale):
    toppra = import_toppra()
    path = _random_path(seed, points)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    spline = toppra.SplineInterpolator(s, path)
    gridpoints = np.linspace(0.0, s[-1], _gridpoint_count(float(s[-1]), RetimeOptions()))
    gridpoints[-1] = spline.path_interval[1]
    constraints = _constraints(V * scale, A * scale)
    instance = toppra.algorithm.TOPPRA(
        list(constraints), spline, gridpoints=gridpoints, solver_wrapper="seidel"
    )
    _, expected, _ = instance.compute_parameterization(0.0, 0.0)
    found = _rest_to_rest_velocities(constraints, spline, gridpoints)
    assert expected is not None and found is not None
    assert np.array_equal(found, expected)


@settings(max_examples=50, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), points=st.integers(1, 8), step=st.floats(0.005, 0.5))
def test_densify_inserts_the_points_an_edge_by_edge_loop_inserts(seed, points, step):
    path = np.random.default_rng(seed).normal(0.0, 1.0, (points, 6))
    expected = [path[0]]
    for a, b in itertools.pairwise(path):
        n = max(1, math.ceil(float(np.max(np.abs(b - a))) / step))
        expected.extend(a + (b - a) * (k / n) for k in range(1, n + 1))
    assert np.array_equal(densify(path, step), np.array(expected))


def test_toppra_is_imported_without_matplotlib_and_its_plotting_still_works():
    code = (
        "import sys\n"
        "from paci_cli.kin.toppra_import import import_toppra\n"
        "toppra = import_toppra()\n"
        "assert 'matplotlib' not in sys.modules and 'matplotlib.pyplot' not in sys.modules\n"
        "import toppra.algorithm.algorithm as algorithm\n"
        "import matplotlib\n"
        "matplotlib.use('Agg')\n"
        "import matplotlib.pyplot as plt\n"
        "assert algorithm.plt.figure is plt.figure  # toppra's stand-in reaches the real one\n"
        "assert sys.modules['matplotlib.pyplot'] is plt and plt.__file__\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT)
