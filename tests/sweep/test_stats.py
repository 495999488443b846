"""The bootstrap interval against the normal theory it approximates for a large sample."""

import numpy as np
import pytest

from f1exp.sweep.stats import bootstrap_band, bootstrap_ci


def test_interval_of_a_large_normal_sample_matches_mean_plus_minus_1_96_standard_errors():
    x = np.random.default_rng(1).normal(3.0, 2.0, size=400)
    mean, low, high = bootstrap_ci(x, 0.95, 20000, seed=0)
    se = x.std(ddof=1) / np.sqrt(x.size)  # sigma / sqrt(n): 0.1
    assert mean == pytest.approx(x.mean())
    assert low == pytest.approx(x.mean() - 1.96 * se, abs=0.15 * se)
    assert high == pytest.approx(x.mean() + 1.96 * se, abs=0.15 * se)


def test_one_value_has_no_spread_and_none_values_are_left_out():
    assert bootstrap_ci([2.5], 0.95, 100, seed=0) == (2.5, 2.5, 2.5)
    assert bootstrap_ci([None, 4.0, None], 0.95, 100, seed=0) == (4.0, 4.0, 4.0)
    assert bootstrap_ci([], 0.95, 100, seed=0) is None


def test_two_values_bound_the_interval_and_the_seed_repeats_it():
    a = bootstrap_ci([1.0, 3.0], 0.95, 1000, seed=7)
    assert a == bootstrap_ci([1.0, 3.0], 0.95, 1000, seed=7)
    # the resampled means of two values are 1, 2 or 3 (probabilities 1/4, 1/2, 1/4)
    assert a == (2.0, 1.0, 3.0)


def test_bad_settings_are_errors():
    with pytest.raises(ValueError, match="confidence"):
        bootstrap_ci([1.0], 1.5, 100, seed=0)
    with pytest.raises(ValueError, match="resamples"):
        bootstrap_ci([1.0], 0.9, 0, seed=0)


def test_band_per_point_equals_the_interval_of_that_point():
    curves = np.array([[0.0, 1.0], [2.0, 5.0], [4.0, 6.0]])
    mean, low, high = bootstrap_band(curves, 0.9, 5000, seed=3)
    assert mean.tolist() == [2.0, 4.0]
    for k in range(2):
        _, lo, hi = bootstrap_ci(curves[:, k], 0.9, 5000, seed=3)
        assert low[k] == pytest.approx(lo) and high[k] == pytest.approx(hi)
