"""The observation contract against independent truth: the beam-angle formula of the public
contract, the observation the env built before the contract owned it, a plain-data round trip."""

import json
import math

import numpy as np
import pytest

from f1exp.config import compose
from f1exp.sensors.lidar import preprocess_scan
from f1exp.sensors.observation import ObservationContract, ObservedScan


def contract(beams=1080, fov=4.7, downsample=10, **scales):
    scan = ObservedScan(
        beams=beams, fov=fov, max_range=30.0, min_range=0.0, offset=0.275, downsample=downsample
    )
    values = dict(speed_scale=5.0, steer_max=0.4189, v_min=0.5, v_max=5.0) | scales
    return ObservationContract(scan, **values)


def old_build_observation(scan, speed, steering, prev_action, *, max_range, downsample,
                          speed_scale, steer_max):  # fmt: skip
    """f1exp.sensors.observation.build_observation as it was before the contract (verbatim)."""

    def unit(v):
        return 0.0 if math.isnan(v) else min(1.0, max(-1.0, v))

    speed, steering = float(speed), float(steering)
    speed = speed if math.isfinite(speed) else 0.0
    steering = min(1.0, max(-1.0, steering / steer_max)) if math.isfinite(steering) else 0.0
    p0, p1 = np.asarray(prev_action, dtype=np.float32).reshape(2).tolist()
    return {
        "lidar": preprocess_scan(scan, max_range, downsample),
        "speed": np.array([speed / speed_scale], dtype=np.float32),
        "steering": np.array([steering], dtype=np.float32),
        "prev_action": np.array([unit(p0), unit(p1)], dtype=np.float32),
    }


@pytest.mark.parametrize("beams,fov,downsample", [(1080, 4.7, 10), (9, math.pi, 3), (360, 6.0, 1)])
def test_observed_angles_are_the_formula_averaged_over_each_pooled_group(beams, fov, downsample):
    c = contract(beams, fov, downsample)
    raw = [-fov / 2 + i * fov / (beams - 1) for i in range(beams)]  # the public formula
    groups = [raw[j : j + downsample] for j in range(0, beams, downsample)]
    expected = [sum(g) / len(g) for g in groups]
    np.testing.assert_allclose(c.observed_angles(), expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(c.scan.raw_angles(), raw, rtol=0, atol=1e-12)
    assert c.observation_space()["lidar"].shape == (beams // downsample,)


def test_the_lidar_key_is_the_minimum_of_each_group_over_max_range():
    c = contract(9, math.pi, 3)
    scan = np.array([5.0, 1.0, 7.0, 30.0, 12.0, 9.0, 3.0, 3.0, 2.5])
    lidar = c.observe(scan, 0.0, 0.0, np.zeros(2))["lidar"]
    np.testing.assert_allclose(lidar, np.array([1.0, 9.0, 2.5]) / 30.0, rtol=1e-6)


def test_observation_is_the_old_build_observation_on_fixed_scans():
    c = contract(speed_scale=8.0, steer_max=0.4)
    rng = np.random.default_rng(7)
    scan = rng.uniform(0.0, 35.0, 1080)
    scan[[3, 100, 555]] = [np.nan, np.inf, -1.0]  # no return, beyond range, a driver error
    cases = [(2.5, 0.2, [0.5, np.nan]), (-1.0, 0.9, [2.0, -3.0]), (np.nan, np.inf, [0.0, 0.1])]
    for speed, steering, prev in cases:
        got = c.observe(scan, speed, steering, np.array(prev))
        want = old_build_observation(
            scan, speed, steering, np.array(prev), max_range=30.0, downsample=10,
            speed_scale=8.0, steer_max=0.4,
        )  # fmt: skip
        assert got.keys() == want.keys()
        for key in want:
            assert got[key].dtype == want[key].dtype == np.float32
            np.testing.assert_array_equal(got[key], want[key])
        assert c.observation_space().contains(got)


def test_round_trip_through_plain_data():
    c = contract(beams=540, downsample=5, v_max=8.0, speed_scale=8.0)
    data = json.loads(json.dumps(c.to_dict()))  # plain: what a checkpoint can hold
    assert ObservationContract.from_dict(data) == c
    assert data["lidar"]["beams"] == 540 and data["action"]["v_max"] == 8.0


def test_from_the_default_env_config_and_from_a_saved_env():
    cfg = compose(["env.action.v_max=8.0"])
    c = ObservationContract.from_env(cfg.env)
    assert c == contract(v_max=8.0, steer_max=float(cfg.vehicle.s_max))
    assert ObservationContract.from_dict(dict(cfg.env)) == c  # extra keys are ignored


def test_differences_name_every_key():
    a, b = contract(), contract(v_max=8.0, speed_scale=8.0)
    assert a.differences(b) == [("speed_scale", 5.0, 8.0), ("action.v_max", 5.0, 8.0)]
    assert a.differences(contract()) == []


def test_errors_name_the_key():
    with pytest.raises(ValueError, match=r"env\.lidar\.downsample=7.*env\.lidar\.beams=1080"):
        contract(downsample=7)
    with pytest.raises(ValueError, match=r"env\.lidar\.beams"):
        contract(beams=1, downsample=1)
    with pytest.raises(ValueError, match=r"env\.speed_scale"):
        contract(speed_scale=0.0)
    env = contract().to_dict()
    del env["lidar"]["max_range"]
    with pytest.raises(KeyError, match=r"checkpoint\.lidar\.max_range"):
        ObservationContract.from_dict(env, where="checkpoint")
