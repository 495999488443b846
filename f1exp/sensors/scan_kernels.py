"""The per-beam loops of `LidarSensor.measure` and `preprocess_scan` (and of `ScanBatch`, which
runs both for several cars in one call), compiled (numba).

Both run on every env step over all 1080 beams, where numpy's cost is its per-call overhead
(about ten array operations each) rather than the arithmetic. Each loop does, per beam, the
operations the numpy form did, in the same order and precision, so the results are bit-equal
(tests/sensors/test_scan_kernels.py keeps the numpy forms as references).

The callers pass contiguous float64 scans (converting, exactly), so each compiles once, at its
first call, into the cache beside this file (`cache=True`); later processes load it there.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def noisy_clipped(true_ranges, noise, noise_std, dropped, min_range, max_range):
    """true + noise x noise_std (noise: standard normal draws, or empty for none); beams where
    `dropped` (empty: none) read max_range; then clipped to [min_range, max_range] as
    np.maximum / np.minimum do (NaN stays NaN). A new float64 array."""
    out = np.empty(true_ranges.shape[0], np.float64)
    _noisy_clipped_into(out, true_ranges, noise, noise_std, dropped, min_range, max_range)
    return out


@numba.njit(cache=True)
def min_pool(ranges, downsample, max_range):
    """float32 (len // downsample,): each group's minimum skipping NaN (np.fmin), narrowed to
    float32, NaN and values above max_range read as max_range, below 0 as 0, then divided by
    max_range in float32 (numpy's arithmetic on the float32 array)."""
    out = np.empty(ranges.shape[0] // downsample, np.float32)
    _min_pool_into(out, ranges, downsample, max_range)
    return out


@numba.njit(cache=True)
def measured_and_pooled(truth, noise, noise_std, dropped, min_range, max_range, downsample,
                        pool_range):  # fmt: skip
    """Several cars' scans at once: row k of `truth` (cars, beams) as noisy_clipped with car k's
    noise_std[k], min_range[k], max_range[k] (noise and dropped: (cars, beams), a car's row
    used only where its noise_std > 0 / where it drops a beam; (cars, 0): none), then
    min_pool'ed with `downsample` and `pool_range`. (measured float64 (cars, beams), pooled
    float32 (cars, beams // downsample)): row k bit-equal to the one-car kernels'."""
    cars, beams = truth.shape
    measured = np.empty((cars, beams), np.float64)
    pooled = np.empty((cars, beams // downsample), np.float32)
    none = np.empty(0, np.float64)
    kept = np.empty(0, np.bool_)
    for k in range(cars):
        draws = noise[k] if noise.shape[1] and noise_std[k] > 0.0 else none
        lost = dropped[k] if dropped.shape[1] and dropped[k].any() else kept
        _noisy_clipped_into(measured[k], truth[k], draws, noise_std[k], lost, min_range[k],
                            max_range[k])  # fmt: skip
        _min_pool_into(pooled[k], measured[k], downsample, pool_range)
    return measured, pooled


@numba.njit(cache=True)
def _noisy_clipped_into(out, true_ranges, noise, noise_std, dropped, min_range, max_range):
    for i in range(out.shape[0]):
        r = true_ranges[i]
        if noise.shape[0]:
            r += noise[i] * noise_std
        if dropped.shape[0] and dropped[i]:
            r = max_range
        if r < min_range:
            r = min_range
        if r > max_range:
            r = max_range
        out[i] = r


@numba.njit(cache=True)
def _min_pool_into(out, ranges, downsample, max_range):
    top = np.float32(max_range)
    for g in range(out.shape[0]):
        m = ranges[g * downsample]
        for i in range(g * downsample + 1, (g + 1) * downsample):
            v = ranges[i]
            if v < m or m != m:
                m = v
        v = np.float32(m)
        if not v <= top:  # NaN or above
            v = top
        if v < 0:
            v = np.float32(0.0)
        out[g] = v / top
