"""ScanMatcher: scans of other geometries land on the model's beams by angle (hand-built cases)."""

from __future__ import annotations

import logging

import numpy as np
import pytest

from f1exp.ros.scan_matching import ScanMatcher
from f1exp.sensors.lidar import LidarSensor

LIDAR = LidarSensor(beams=1080, fov=4.7, max_range=30.0, min_range=0.0, noise_std=0.0, offset=0.275)
STEP = LIDAR.angle_increment
TOL = 0.005


@pytest.fixture
def matcher():
    return ScanMatcher(LIDAR.angles(), "resample", TOL)


def ranges(n, seed=0):
    return np.random.default_rng(seed).uniform(0.5, 20.0, n).astype(np.float32)


def test_same_geometry_passes_through(matcher):
    r = ranges(1080)
    assert matcher.match(r, -2.35, STEP) is r


def test_f1tenth_gym_ros_increment_is_within_tolerance(matcher):
    # f1tenth_gym_ros advertises fov / beams; its last beam is fov / 1080 = 0.00435 rad off.
    r = ranges(1080)
    assert matcher.match(r, -2.35, 4.7 / 1080) is r


def test_denser_scan_takes_min_of_the_beams_in_each_model_beam(matcher):
    # 2160 beams at half spacing, offset a quarter step: beams 2i and 2i+1 fall on model beam i.
    r = ranges(2160)
    out = matcher.match(r, -2.35 - STEP / 4, STEP / 2)
    np.testing.assert_array_equal(out, np.minimum(r[0::2], r[1::2]))


def test_sparser_scan_fills_each_model_beam_from_the_nearest(matcher):
    # 540 beams at twice the spacing, 0.1 step late: model beams 2j and 2j+1 are nearest to j.
    r = ranges(540)
    out = matcher.match(r, -2.35 + 0.1 * STEP, 2 * STEP)
    np.testing.assert_array_equal(out, np.repeat(r, 2))


def test_reversed_scan_is_flipped(matcher):
    r = ranges(1080)
    out = matcher.match(r, 2.35, -STEP)
    np.testing.assert_array_equal(out, r[::-1])


def test_narrower_scan_extends_its_edge_beams(matcher):
    # 1000 of the model's beams, from model beam 40 on: 40 uncovered beams at each end.
    r = ranges(1000)
    out = matcher.match(r, float(LIDAR.angles()[40]), STEP)
    np.testing.assert_array_equal(out[40:1040], r)
    assert np.all(out[:40] == r[0]) and np.all(out[1040:] == r[-1])


def test_nan_beams_do_not_hide_real_returns(matcher):
    r = ranges(2160)
    r[0], r[2], r[3] = np.nan, np.nan, np.nan  # model beam 0: (nan, r1); model beam 1: (nan, nan)
    out = matcher.match(r, -2.35 - STEP / 4, STEP / 2)
    assert out[0] == r[1] and np.isnan(out[1])
    r[4], r[5] = -np.inf, 3.0  # a driver error stays the minimum (preprocess_scan reads it as 0)
    assert matcher.match(r, -2.35 - STEP / 4, STEP / 2)[2] == -np.inf


def test_refuse_mode_drops_mismatched_scans_with_one_log_line(caplog):
    matcher = ScanMatcher(LIDAR.angles(), "refuse", TOL)
    with caplog.at_level(logging.INFO, logger="f1exp.ros.scan_matching"):
        for _ in range(5):
            assert matcher.match(ranges(720), -2.35, 4.7 / 719) is None
        assert len(caplog.records) == 1 and "720 beams" in caplog.text
        r = ranges(1080)
        assert matcher.match(r, -2.35, STEP) is r
        assert len(caplog.records) == 2 and "match" in caplog.records[1].message


@pytest.mark.parametrize(
    ("n", "angle_min", "increment"), [(0, -2.35, STEP), (1080, np.nan, STEP), (1080, -2.35, 0.0)]
)
def test_unusable_geometry_is_refused_in_any_mode(matcher, n, angle_min, increment):
    assert matcher.match(ranges(n), angle_min, increment) is None


def test_bad_mode_names_the_key():
    with pytest.raises(ValueError, match="ros.driver.scan_mismatch"):
        ScanMatcher(LIDAR.angles(), "interpolate", TOL)


def test_a_nan_geometry_is_reported_once(matcher, caplog):
    with caplog.at_level(logging.INFO, logger="f1exp.ros.scan_matching"):
        for _ in range(3):
            assert matcher.match(ranges(1080), -2.35, float("nan")) is None
    assert len(caplog.records) == 1
