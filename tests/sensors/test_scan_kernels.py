"""The compiled per-beam loops (f1exp.sensors.scan_kernels) against the numpy forms they
replaced in LidarSensor.measure and preprocess_scan: the same values, bit for bit, and the same
random draws."""

import numpy as np
import pytest

from f1exp.sensors.lidar import LidarSensor, preprocess_scan

SPECIAL = [np.nan, np.inf, -np.inf, -0.0, 0.0, -3.0, 1e39, -1e39, 5e-324, 29.999999, 30.0, 31.0]


def numpy_measure(sensor: LidarSensor, true_ranges, rng):
    ranges = np.array(true_ranges, dtype=np.float64)
    if sensor.noise_std > 0.0:
        noise = rng.standard_normal(ranges.shape)
        noise *= sensor.noise_std
        ranges += noise
    if sensor.dropout > 0.0:
        ranges[rng.random(ranges.shape) < sensor.dropout] = sensor.max_range
    np.maximum(ranges, sensor.min_range, out=ranges)
    return np.minimum(ranges, sensor.max_range, out=ranges)


def numpy_preprocess(ranges, max_range, downsample):
    r = np.asarray(ranges)
    with np.errstate(over="ignore"):
        r = np.fmin.reduce(r.reshape(-1, downsample), axis=1).astype(np.float32)
    r = np.fmax(np.fmin(r, max_range), 0.0)
    return (r / max_range).astype(np.float32)


def scans(rng, count=40, beams=1080):
    """Random scans with special values sprinkled in, NaN-only groups among them."""
    out = rng.uniform(-2.0, 40.0, (count, beams))
    mask = rng.random(out.shape) < 0.05
    out[mask] = rng.choice(SPECIAL, mask.sum())
    out[0, :20] = np.nan
    return out


def same(a, b):
    return a.dtype == b.dtype and a.shape == b.shape and np.array_equal(a, b, equal_nan=True)


@pytest.mark.parametrize("downsample", [1, 3, 10, 1080])
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_min_pool_equals_numpy(downsample, dtype):
    rng = np.random.default_rng(0)
    with np.errstate(over="ignore"):
        batch = scans(rng).astype(dtype)
    for max_range in (30.0, 10.0, 0.3):
        for scan in batch:
            assert same(preprocess_scan(scan, max_range, downsample),
                        numpy_preprocess(scan, max_range, downsample))  # fmt: skip


def test_min_pool_takes_lists_ints_and_strided_views():
    rng = np.random.default_rng(1)
    scan = scans(rng, 1)[0]
    assert same(preprocess_scan(scan.tolist(), 30.0, 10), numpy_preprocess(scan, 30.0, 10))
    assert same(preprocess_scan(scan[::2], 30.0, 10), numpy_preprocess(scan[::2], 30.0, 10))
    ints = rng.integers(-5, 50, 1080)
    assert same(preprocess_scan(ints, 30.0, 10), numpy_preprocess(ints, 30.0, 10))
    assert preprocess_scan(np.zeros(0), 30.0, 10).shape == (0,)


@pytest.mark.parametrize(
    ("noise_std", "dropout", "min_range"), [(0.0, 0.0, 0.0), (0.02, 0.0, 0.0), (0.05, 0.1, 0.2)]
)
def test_measure_equals_numpy_and_draws_the_same_numbers(noise_std, dropout, min_range):
    sensor = LidarSensor(beams=1080, fov=4.7, max_range=30.0, min_range=min_range,
                         noise_std=noise_std, offset=0.275, dropout=dropout)  # fmt: skip
    truth = scans(np.random.default_rng(2), 20)
    ours, theirs = np.random.default_rng(7), np.random.default_rng(7)
    for scan in truth:
        kept = scan.copy()
        assert same(sensor.measure(scan, ours), numpy_measure(sensor, scan, theirs))
        assert same(scan, kept)  # the caller's array stays exact
    assert ours.random() == theirs.random()  # the generators went the same way


def test_measure_keeps_the_shape_and_takes_float32():
    sensor = LidarSensor(beams=4, fov=1.0, max_range=10, min_range=0, noise_std=0.01, offset=0)
    truth = np.full((2, 3), 5.0, np.float32)
    ours, theirs = np.random.default_rng(3), np.random.default_rng(3)
    assert same(sensor.measure(truth, ours), numpy_measure(sensor, truth, theirs))


def test_a_scan_batch_measures_and_pools_each_car_as_one_car_at_a_time():
    # ScanBatch (the multi-car env's one call per step) against LidarSensor.measure and
    # preprocess_scan car by car: the same numbers and the same draws from each car's generator,
    # with cars of different noise, dropout and range limits side by side.
    from f1exp.sensors.lidar import ScanBatch

    base = dict(beams=1080, fov=4.7, offset=0.275)
    sensors = [
        LidarSensor(max_range=30.0, min_range=0.0, noise_std=0.0, **base),
        LidarSensor(max_range=30.0, min_range=0.06, noise_std=0.05, dropout=0.05, **base),
        LidarSensor(max_range=20.0, min_range=0.1, noise_std=0.0, dropout=0.2, **base),
        LidarSensor(max_range=30.0, min_range=0.0, noise_std=0.02, **base),
    ]
    rng = np.random.default_rng(5)
    with np.errstate(over="ignore"):
        truth = scans(rng, count=len(sensors))
    for downsample in (1, 10):
        batch = ScanBatch(sensors, downsample, 30.0)
        mine = [np.random.default_rng(k) for k in range(len(sensors))]
        theirs = [np.random.default_rng(k) for k in range(len(sensors))]
        for _ in range(3):  # the generators advance alike, step after step
            measured, pooled = batch.measure(truth, mine)
            for k, sensor in enumerate(sensors):
                want = sensor.measure(truth[k], theirs[k])
                assert same(measured[k], want)
                assert same(pooled[k], preprocess_scan(want, 30.0, downsample))
    with pytest.raises(ValueError, match="downsample=7 divides"):
        ScanBatch(sensors, 7, 30.0)
