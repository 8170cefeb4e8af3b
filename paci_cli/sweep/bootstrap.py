"""The BCa bootstrap interval of a mean: ``scipy.stats.bootstrap``'s numbers, bit for bit.

``scipy.stats.bootstrap(..., method="BCa")`` of a one-sample mean is a few array operations,
but importing ``scipy.stats`` costs about 0.6 s of CPU, a large share of a sweep's fixed cost.
:func:`bca_mean_interval` performs the same operations in the same order on the same arrays
(resample indices from the same generator call, the jackknife acceleration, the normal
functions ``ndtr``/``ndtri`` of ``scipy.special`` and ``scipy.stats.quantile``'s linear
interpolation), so it returns the same floats; tests/sweep/test_bootstrap.py compares them with
scipy's own ``bootstrap`` bit for bit. The two normal functions are imported from
``scipy.special`` (about 0.15 s, a quarter of ``scipy.stats``).
"""

from __future__ import annotations

from typing import Any

import numpy as np


def _normal() -> tuple[Any, Any]:
    """The standard normal CDF and its inverse (``scipy.special.ndtr``, ``ndtri``)."""
    from scipy.special import ndtr, ndtri

    return ndtr, ndtri


def _linear_quantiles(values: np.ndarray, p: np.ndarray) -> np.ndarray:
    """``scipy.stats.quantile(values, p, axis=-1)`` (method ``linear``) of a 1-D sample."""
    y = np.sort(values, axis=-1, kind=None)
    n = np.asarray([y.shape[-1]], dtype=y.dtype)
    mask = (p > 1) | (p < 0) | np.isnan(p)
    p = np.where(mask, 0.5, p)
    m = 1 - p
    jg = p * n + m
    jp1 = jg // 1
    j = jp1 - 1
    g = jg % 1
    g = np.where(j < 0, 0, g)
    j = np.clip(j, 0.0, n - 1)
    jp1 = np.clip(jp1, 0.0, n - 1)
    res = (1 - g) * np.take_along_axis(y, j.astype(np.int64), axis=-1) + g * np.take_along_axis(
        y, jp1.astype(np.int64), axis=-1
    )
    return np.where(mask, np.nan, res)


def bca_mean_interval(
    data: np.ndarray, resamples: int, confidence: float, rng: np.random.Generator
) -> tuple[float, float]:
    """The two-sided BCa bootstrap interval of the mean of ``data`` (1-D, two or more values).

    What ``scipy.stats.bootstrap((data,), np.mean, n_resamples=resamples,
    confidence_level=confidence, method="BCa", rng=rng, vectorized=True)`` returns as its
    interval, NaN where scipy's is NaN (a degenerate bootstrap distribution).
    """
    ndtr, ndtri = _normal()
    n = data.shape[-1]
    with np.errstate(all="ignore"):
        # the bootstrap distribution: one batch of resamples, as scipy draws it
        i = rng.integers(0, n, (resamples, n), dtype=np.int64, endpoint=False)
        theta_hat_b = np.mean(data[..., i], axis=-1)
        alpha = (1 - confidence) / 2
        # z0_hat: scipy's percentile of score (its 'mean' kind) of the sample's mean
        theta_hat = np.expand_dims(np.mean(data, axis=-1), axis=-1)
        below = np.count_nonzero(theta_hat_b < theta_hat, axis=-1)
        at_or_below = np.count_nonzero(theta_hat_b <= theta_hat, axis=-1)
        percentile = np.asarray(below + at_or_below).astype(theta_hat.dtype) / (2 * resamples)
        z0_hat = ndtri(np.asarray(percentile, dtype=theta_hat.dtype))
        # a_hat: the jackknife acceleration (each row leaves one observation out)
        keep = np.ones((n, n), dtype=bool)
        np.fill_diagonal(keep, False)
        rows = np.broadcast_to(np.arange(n), (n, n))[keep].reshape((n, n - 1))
        theta_hat_i = np.concatenate([np.mean(data[..., rows], axis=-1)], axis=-1)
        count = float(theta_hat_i.shape[-1])
        theta_hat_dot = np.mean(theta_hat_i, axis=-1, keepdims=True)
        u = (count - 1) * (theta_hat_dot - theta_hat_i)
        num = np.sum(u**3, axis=-1) / count**3
        den = np.sum(u**2, axis=-1) / count**2
        a_hat = 1 / 6 * (0 + num) / (0 + den) ** (3 / 2)
        z_alpha = float(ndtri(alpha))
        num1 = z0_hat + z_alpha
        alpha_1 = ndtr(z0_hat + num1 / (1 - a_hat * num1))
        num2 = z0_hat + -z_alpha
        alpha_2 = ndtr(z0_hat + num2 / (1 - a_hat * num2))
        ci = _linear_quantiles(theta_hat_b, np.stack((alpha_1, alpha_2), axis=-1))
    return float(ci[..., 0]), float(ci[..., 1])
