"""The statistics of a grid point's execution times: mean and a 95 % interval that suits them.

Execution times are positive and skewed (an execution that waits or goes around takes much
longer than one that does not), and a point may have few completed executions. A Student-t
interval of the mean assumes a symmetric distribution and, with few samples and one long
execution, reaches below zero seconds. paci uses the **bias-corrected and accelerated (BCa)
bootstrap** of the mean (``scipy.stats.bootstrap``'s numbers, 9 999 resamples, computed by
:mod:`paci_cli.sweep.bootstrap` without importing ``scipy.stats``) instead: it adapts to the
skew, and its bounds are means of resamples, so they lie within the observed times (never
below zero). Its generator is seeded from the sweep's seed and the point, so the same rows give
the same summary bytes. Below :data:`MIN_COMPLETED` completed executions any interval is a poor
estimate: the point is marked ``few`` (and drawn without an interval); with all times equal the
interval is that time.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

MIN_COMPLETED = 5
"""Fewest completed executions for which a point's interval is drawn as an estimate."""

RESAMPLES = 9999
"""Bootstrap resamples per point."""

METHOD = "bca-bootstrap"
"""The interval method, as written in summary.csv."""


class TimeStats(NamedTuple):
    """Mean, median, standard deviation and 95 % interval of a point's times [s].

    Attributes:
        n: how many times (completed executions) they are computed from.
        few: ``n`` < :data:`MIN_COMPLETED`: the interval is not a reliable estimate.
    """

    n: int
    mean: float
    median: float
    std: float
    low: float
    high: float
    few: bool


def interval_seed(seed: int, point: int) -> int:
    """The bootstrap generator's seed for a point of a sweep."""
    digest = hashlib.sha256(f"interval:{seed}:{point}".encode()).digest()
    return int.from_bytes(digest[:8], "little")


def time_stats(times: Sequence[float], seed: int) -> TimeStats:
    """Statistics of ``times`` [s], the bootstrap seeded by ``seed`` (:func:`interval_seed`)."""
    n = len(times)
    if n == 0:
        return TimeStats(0, math.nan, math.nan, math.nan, math.nan, math.nan, True)
    data = np.asarray(times, dtype=float)
    mean = float(np.mean(data))
    median = float(np.median(data))
    std = float(np.std(data, ddof=1)) if n > 1 else math.nan
    few = n < MIN_COMPLETED
    if n == 1:
        return TimeStats(n, mean, median, std, math.nan, math.nan, few)
    if float(np.ptp(data)) == 0.0:
        return TimeStats(n, mean, median, std, mean, mean, few)
    from paci_cli.sweep.bootstrap import bca_mean_interval

    low, high = bca_mean_interval(data, RESAMPLES, 0.95, np.random.default_rng(seed))
    if not (math.isfinite(low) and math.isfinite(high)):
        low, high = float(np.min(data)), float(np.max(data))
    return TimeStats(n, mean, median, std, low, high, few)
