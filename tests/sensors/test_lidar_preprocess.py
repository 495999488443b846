import numpy as np
import pytest

from f1exp.sensors.lidar import LidarSensor, preprocess_scan
from f1exp.sensors.observation import ObservationContract, ObservedScan


def test_beam_angles_follow_f1tenth_gym_convention():
    lidar = LidarSensor(beams=1080, fov=4.7, max_range=30, min_range=0, noise_std=0, offset=0.275)
    a = lidar.angles()
    assert a[0] == pytest.approx(-2.35)
    assert a[-1] == pytest.approx(2.35)
    assert np.diff(a) == pytest.approx(np.full(1079, 4.7 / 1079))


def test_preprocess_cleans_min_pools_and_normalises():
    ranges = np.array([1.0, np.nan, 3.0, np.inf, -2.0, 5.0, 40.0, -np.inf, 6.0])
    obs = preprocess_scan(ranges, max_range=10.0, downsample=3)
    # groups: [1, 10(nan), 3] -> 1; [10(inf), 0(neg), 5] -> 0; [10(clipped 40), 0(-inf), 6] -> 0
    np.testing.assert_allclose(obs, [0.1, 0.0, 0.0])
    assert obs.dtype == np.float32
    assert np.all(np.isfinite(obs))


def test_preprocess_keeps_thin_obstacle():
    ranges = np.full(1080, 8.0)
    ranges[537] = 0.5  # one beam hits a thin post
    obs = preprocess_scan(ranges, max_range=30.0, downsample=10)
    assert obs.shape == (108,)
    assert obs[53] == pytest.approx(0.5 / 30.0)
    assert np.count_nonzero(obs < 8.0 / 30.0 - 1e-6) == 1


@pytest.mark.parametrize("bad", [0, 7])
def test_preprocess_rejects_bad_downsample(bad):
    with pytest.raises(ValueError, match="downsample"):
        preprocess_scan(np.ones(1080), 30.0, bad)


def test_measure_adds_noise_and_clips():
    lidar = LidarSensor(beams=4, fov=1.0, max_range=10, min_range=0, noise_std=0.01, offset=0)
    rng = np.random.default_rng(0)
    truth = np.full(4, 5.0)
    samples = np.stack([lidar.measure(truth, rng) for _ in range(4000)])
    assert samples.std() == pytest.approx(0.01, rel=0.05)
    assert lidar.measure(np.full(4, 50.0), rng).max() <= 10.0


def test_observation_matches_space():
    scan = ObservedScan(beams=1080, fov=4.7, max_range=30.0, min_range=0.0, offset=0.275,
                        downsample=10)  # fmt: skip
    contract = ObservationContract(scan, speed_scale=5.0, steer_max=0.4, v_min=0.5, v_max=5.0)
    space = contract.observation_space()
    obs = contract.observe(np.full(1080, 3.0), 2.5, 0.2, np.array([0.5, np.nan]))
    assert space.contains(obs)
    assert obs["speed"][0] == pytest.approx(0.5)
    assert obs["steering"][0] == pytest.approx(0.5)
    np.testing.assert_array_equal(obs["prev_action"], [0.5, 0.0])
