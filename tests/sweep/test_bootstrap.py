"""The sweep's BCa interval is scipy.stats.bootstrap's, bit for bit, without importing it."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from paci_cli.sweep.bootstrap import bca_mean_interval


def _scipy_interval(data: np.ndarray, resamples: int, seed: int) -> tuple[float, float]:
    from scipy.stats import bootstrap

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = bootstrap(
            (data,),
            np.mean,
            n_resamples=resamples,
            confidence_level=0.95,
            method="BCa",
            random_state=np.random.default_rng(seed),
            vectorized=True,
        )
    return float(result.confidence_interval.low), float(result.confidence_interval.high)


def _same(a: tuple[float, float], b: tuple[float, float]) -> bool:
    return bool(np.array_equal(np.array(a), np.array(b), equal_nan=True))


times = st.lists(
    st.one_of(
        st.floats(min_value=0.05, max_value=300.0, allow_nan=False),
        st.sampled_from([4.0, 4.5, 12.25, 19.0]),  # ties, as completed executions often have
    ),
    min_size=2,
    max_size=30,
)


@settings(deadline=None, max_examples=120)
@given(times, st.integers(0, 2**63 - 1), st.sampled_from([9999, 999, 50]))
def test_interval_is_scipys_bit_for_bit(values, seed, resamples):
    data = np.asarray(values, dtype=float)
    ours = bca_mean_interval(data, resamples, 0.95, np.random.default_rng(seed))
    assert _same(ours, _scipy_interval(data, resamples, seed))


@pytest.mark.parametrize(
    ("data", "resamples", "seed"),
    [
        ([2.0, 2.0, 2.0], 5, 6),  # equal times: no spread, no interval
        ([7.0, 7.0, 7.0, 1.0, 7.0], 2, 13),  # every resample on one side of the mean
        ([1.0, 1.0, 2.0, 7.0, 1.0], 3, 20),
    ],
)
def test_degenerate_distributions_give_nan_as_scipy_does(data, resamples, seed):
    array = np.asarray(data)
    ours = bca_mean_interval(array, resamples, 0.95, np.random.default_rng(seed))
    assert np.isnan(ours[0]) and np.isnan(ours[1])
    assert _same(ours, _scipy_interval(array, resamples, seed))


def test_a_fresh_process_summarises_without_importing_scipy_stats():
    code = """
        import json, sys
        from paci_cli.sweep.stats import time_stats
        stats = time_stats([4.0, 4.2, 19.0, 7.5, 6.1, 5.5], 11)
        print(json.dumps({"stats": "scipy.stats" in sys.modules, "low": stats.low}))
    """
    done = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code.rstrip())],
        capture_output=True,
        text=True,
        check=False,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout.strip().splitlines()[-1])
    assert out["stats"] is False
    assert 4.0 <= out["low"] <= 19.0
