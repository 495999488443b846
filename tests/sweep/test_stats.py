"""The group aggregate: rliable's interquartile mean against a hand-computed one, its
stratified bootstrap interval, and no interval from fewer than min_runs runs."""

import numpy as np
import pytest

from f1exp.sweep.stats import iqm, iqm_interval, run_fractions


def test_iqm_of_eight_values_is_the_mean_of_the_middle_four():
    values = [9.0, 1.0, 100.0, 3.0, -50.0, 4.0, 2.0, 5.0]  # sorted: -50 1 | 2 3 4 5 | 9 100
    assert iqm(values) == pytest.approx((2.0 + 3.0 + 4.0 + 5.0) / 4)
    est = iqm_interval(values, 0.95, 2000, seed=0, min_runs=3)
    assert est.iqm == pytest.approx(3.5) and est.n == 8


def test_fewer_than_min_runs_give_the_values_and_no_interval():
    est = iqm_interval([1.5, None, 1.2], 0.95, 1000, seed=0, min_runs=3)
    assert est.values == (1.5, 1.2) and est.low is None and est.high is None
    assert iqm_interval([], 0.95, 1000, seed=0, min_runs=3) is None
    three = iqm_interval([1.0, 2.0, 4.0], 0.95, 1000, seed=0, min_runs=3)
    assert three.low is not None and three.low <= three.iqm <= three.high


def test_the_interval_of_a_large_sample_brackets_its_iqm_and_the_seed_repeats_it():
    x = np.random.default_rng(1).normal(3.0, 2.0, size=200)
    a = iqm_interval(x, 0.95, 2000, seed=7, min_runs=3)
    assert a == iqm_interval(x, 0.95, 2000, seed=7, min_runs=3)
    assert a.low < a.iqm < a.high
    assert a.low == pytest.approx(3.0, abs=0.8) and a.high == pytest.approx(3.0, abs=0.8)
    assert a.high - a.low < 1.2  # about 2 x 1.96 x 1.1 sigma / sqrt(n): 0.6


def test_bad_settings_are_errors_naming_the_setting():
    with pytest.raises(ValueError, match="confidence"):
        iqm_interval([1.0], 1.5, 100, seed=0, min_runs=3)
    with pytest.raises(ValueError, match="resamples"):
        iqm_interval([1.0], 0.9, 0, seed=0, min_runs=3)
    with pytest.raises(ValueError, match="min_runs"):
        iqm_interval([1.0], 0.9, 100, seed=0, min_runs=1)


def test_a_performance_profile_counts_the_runs_above_each_threshold():
    fractions = run_fractions([0.5, 1.0, 2.0, 3.0], np.array([0.0, 0.5, 1.5, 3.0]))
    assert fractions.tolist() == [1.0, 0.75, 0.5, 0.0]
