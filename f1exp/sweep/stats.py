"""The percentile bootstrap confidence interval of a mean (Efron & Tibshirani 1993, ch. 13):
resample the runs with replacement, take each resample's mean, read the interval off the
means' quantiles. With a handful of seeds per group it says how far apart two groups must be
before a difference means anything."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def bootstrap_ci(
    values: Sequence[float], confidence: float, resamples: int, seed: int
) -> tuple[float, float, float] | None:
    """(mean, low, high) of the values; None without values. One value: no spread to resample
    (low = high = the value)."""
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must lie in (0, 1), got {confidence}")
    if resamples < 1:
        raise ValueError(f"resamples must be at least 1, got {resamples}")
    x = np.asarray([v for v in values if v is not None], dtype=float)
    if x.size == 0:
        return None
    rng = np.random.default_rng(seed)
    means = x[rng.integers(0, x.size, size=(resamples, x.size))].mean(axis=1)
    tail = (1.0 - confidence) / 2.0
    low, high = np.quantile(means, [tail, 1.0 - tail])
    return float(x.mean()), float(low), float(high)


def bootstrap_band(
    curves: np.ndarray, confidence: float, resamples: int, seed: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The same for curves on a shared grid (runs x points): mean, low, high per point."""
    rng = np.random.default_rng(seed)
    n = curves.shape[0]
    picks = rng.integers(0, n, size=(resamples, n))
    means = curves[picks].mean(axis=1)  # resamples x points
    tail = (1.0 - confidence) / 2.0
    low, high = np.quantile(means, [tail, 1.0 - tail], axis=0)
    return curves.mean(axis=0), low, high
