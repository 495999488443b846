"""The learning-curve picture's numbers: runs on one step grid, the group's median and its
min-max band, from known series."""

import numpy as np
import pytest

from f1exp.sweep.curves import MINUTES, _with_minutes, group_curves


def test_median_and_min_max_band_of_three_known_runs():
    steps = np.array([0.0, 10.0])
    curves = [(steps, np.array([0.0, 1.0])), (steps, np.array([0.0, 2.0])),
              (steps, np.array([0.0, 4.0]))]  # fmt: skip
    grid, ys, median, low, high = group_curves(curves, points=3)
    assert grid.tolist() == [0.0, 5.0, 10.0]
    assert ys[:, 1].tolist() == [0.5, 1.0, 2.0]  # interpolated halfway
    assert median.tolist() == [0.0, 1.0, 2.0]
    assert low.tolist() == [0.0, 0.5, 1.0] and high.tolist() == [0.0, 2.0, 4.0]


def test_a_short_run_does_not_cut_the_others_short():
    long = (np.array([1000.0, 2000.0, 3000.0]), np.array([0.2, 0.6, 1.0]))
    short = (np.array([1000.0]), np.array([0.4]))  # one evaluation so far
    grid, ys, median, low, high = group_curves([long, short], points=5)
    assert grid[0] == 1000.0 and grid[-1] == 3000.0  # not one dot at step 1000
    assert np.isnan(ys[1, 1:]).all()  # the short run is not extended past its point
    assert median[0] == pytest.approx(0.3) and (low[0], high[0]) == (0.2, 0.4)
    assert median[-1] == pytest.approx(1.0) and low[-1] == high[-1] == pytest.approx(1.0)


def test_runs_with_one_shared_point_give_one_grid_point():
    grid, _, median, low, high = group_curves(
        [(np.array([400.0]), np.array([0.1])), (np.array([400.0]), np.array([0.3]))]
    )
    assert grid.tolist() == [400.0]
    assert median[0] == pytest.approx(0.2) and (low[0], high[0]) == (0.1, 0.3)


def test_evaluations_are_placed_at_their_training_minute():
    steps = np.array([1000.0, 2000.0, 3000.0])
    scalars = {
        "eval/progress": (steps, np.array([0.1, 0.5, 1.2]), steps),
        "eval/minutes": (steps[:2], np.array([3.0, 7.5]), steps[:2]),  # the last not yet logged
    }
    minutes, progress = _with_minutes(scalars)[MINUTES]
    assert minutes.tolist() == [3.0, 7.5] and progress.tolist() == [0.1, 0.5]
    assert MINUTES not in _with_minutes({"eval/progress": scalars["eval/progress"]})
