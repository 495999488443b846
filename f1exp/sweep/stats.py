"""The aggregate of a group's runs (Agarwal et al. 2021, "Deep RL at the edge of the
statistical precipice", through their rliable): the interquartile mean (the mean of the middle
50 % of the runs, robust to one lucky or broken seed) and its stratified bootstrap confidence
interval. Fewer than `min_runs` runs give no interval: a bootstrap of two values only restates
them."""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Estimate:
    values: tuple[float, ...]  # the runs' own numbers
    iqm: float
    low: float | None  # None: too few runs for an interval
    high: float | None

    @property
    def n(self) -> int:
        return len(self.values)


def iqm(values: Sequence[float]) -> float:
    """rliable's interquartile mean: scipy's 25 % trimmed mean over every run."""
    from rliable import metrics

    return float(metrics.aggregate_iqm(np.asarray(values, dtype=float).reshape(-1, 1)))


def iqm_interval(
    values: Sequence[float | None], confidence: float, resamples: int, seed: int, min_runs: int
) -> Estimate | None:
    """The IQM of the values (None left out) and, from `min_runs` values on, its percentile
    stratified bootstrap interval (rliable.library.get_interval_estimates); None without
    values."""
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must lie in (0, 1), got {confidence}")
    if resamples < 1:
        raise ValueError(f"resamples must be at least 1, got {resamples}")
    if min_runs < 2:
        raise ValueError(f"min_runs must be at least 2 (one run has no spread), got {min_runs}")
    x = np.asarray([v for v in values if v is not None], dtype=float)
    if x.size == 0:
        return None
    point = iqm(x)
    if x.size < min_runs:
        return Estimate(tuple(x.tolist()), point, None, None)
    from rliable import library, metrics

    # rliable logs a line per estimate through absl ("Calculating estimates for group ..."):
    # dozens at the end of every sweep
    logging.getLogger("absl").setLevel(logging.WARNING)

    scores = {"group": x.reshape(-1, 1)}  # runs x tasks: one task, the track
    # rliable 1.2 draws its resamples from numpy's global generator whatever random_state it is
    # given (StratifiedBootstrap.update_indices): seed that one, then put it back as it was
    state = np.random.get_state()  # noqa: NPY002 (the generator rliable uses)
    np.random.seed(int(seed))  # noqa: NPY002
    try:
        _, intervals = library.get_interval_estimates(
            scores,
            lambda s: np.array([metrics.aggregate_iqm(s)]),
            reps=int(resamples),
            confidence_interval_size=float(confidence),
        )
    finally:
        np.random.set_state(state)  # noqa: NPY002
    low, high = intervals["group"][:, 0]
    return Estimate(tuple(x.tolist()), point, float(low), float(high))


def run_fractions(values: Sequence[float], thresholds: np.ndarray) -> np.ndarray:
    """A performance profile: the fraction of runs scoring above each threshold."""
    x = np.asarray(values, dtype=float).reshape(-1, 1)
    return np.mean(x > np.asarray(thresholds, dtype=float)[None, :], axis=0)
