"""Domain randomisation: every parameter really changes the simulation, the draws are seeded
and reported, bad ranges name their key."""

import functools
import math

import numpy as np
import pytest
from hydra.utils import instantiate
from omegaconf import OmegaConf

import f1exp
from f1exp.config import group_option
from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.randomize import (
    PARAMETERS,
    VEHICLE,
    ActionDelay,
    DomainRandomizer,
    randomized_lidar,
    randomized_vehicle,
)

NOMINAL = instantiate(group_option("vehicle", "f1tenth"))
LIDAR = LidarSensor(beams=3, fov=math.pi, max_range=30.0, min_range=0.0, noise_std=0.0,
                    offset=0.275)  # fmt: skip
TRACK = instantiate(
    OmegaConf.merge(
        group_option("track", "oval"), {"straight_length": 0.0, "radius": 8.0, "width": 12.0}
    )  # fmt: skip
)
# A draw of each vehicle parameter far enough from nominal to matter within 2 s
CHANGED = {
    "friction_scale": 0.6,
    "mass_scale": 0.8,
    "accel_scale": 0.4,
    "top_speed": 2.5,
    "steer_max_scale": 0.5,
    "steer_rate_scale": 0.2,
}


@functools.cache
def backend(sim_name: str):
    return instantiate(group_option("sim", sim_name))(track=TRACK, vehicle=NOMINAL, lidar=LIDAR)


def drive(sim_name: str, vehicle) -> np.ndarray:
    """Poses of 2 s of full throttle to 4 m/s with the wheel swung hard left, then right."""
    sim = backend(sim_name)
    sim.set_vehicle(vehicle)
    sim.reset(TRACK.pose_at(0.0))
    steps = round(2.0 / sim.control_dt)
    poses = [sim.step(0.4 if k < steps // 2 else -0.4, 4.0).pose for k in range(steps)]
    return np.array(poses)


@functools.cache
def nominal(sim_name: str) -> np.ndarray:
    return drive(sim_name, NOMINAL)


def test_the_generalist_ranges_name_every_parameter():
    cfg = group_option("randomize", "generalist")
    assert set(cfg.ranges) == set(PARAMETERS)
    assert group_option("randomize", "none").ranges == {}


@pytest.mark.parametrize("sim_name", ["single_track", "mujoco"])
@pytest.mark.parametrize("name", VEHICLE)
def test_each_vehicle_parameter_changes_the_trajectory(sim_name, name):
    changed = drive(sim_name, randomized_vehicle(NOMINAL, {name: CHANGED[name]}))
    assert np.max(np.hypot(*(changed - nominal(sim_name))[:, :2].T)) > 0.01, name


@pytest.mark.parametrize("sim_name", ["single_track", "mujoco"])
def test_the_nominal_car_again_drives_as_before(sim_name):
    """set_vehicle changes the built model in place: setting the nominal car back after every
    parameter changed at once restores the nominal trajectory exactly."""
    reference = nominal(sim_name)
    drive(sim_name, randomized_vehicle(NOMINAL, CHANGED))
    np.testing.assert_allclose(drive(sim_name, NOMINAL), reference, atol=1e-12)


@pytest.mark.parametrize("sim_name", ["single_track", "mujoco"])
def test_top_speed_and_steering_limits_bound_the_car(sim_name):
    sim = instantiate(group_option("sim", sim_name))(track=TRACK, vehicle=NOMINAL, lidar=LIDAR)
    sim.set_vehicle(randomized_vehicle(NOMINAL, {"top_speed": 2.5, "steer_max_scale": 0.5}))
    sim.reset(TRACK.pose_at(0.0))
    states = [sim.step(0.4, 4.0) for _ in range(75)]
    assert max(s.speed for s in states) <= 2.5 + 0.05
    assert max(abs(s.steer) for s in states) <= 0.5 * NOMINAL.s_max + 1e-3


def test_dropout_reads_max_range_and_noise_spreads_the_scan():
    truth = np.full(20000, 5.0)
    rng = np.random.default_rng(0)
    dropped = randomized_lidar(LIDAR, {"lidar_dropout": 0.25}).measure(truth, rng)
    assert set(np.unique(dropped)) == {5.0, 30.0}
    assert np.mean(dropped == 30.0) == pytest.approx(0.25, abs=0.02)
    assert np.all(randomized_lidar(LIDAR, {"lidar_dropout": 1.0}).measure(truth, rng) == 30.0)
    noisy = randomized_lidar(LIDAR, {"lidar_noise_std": 0.05}).measure(truth, rng)
    assert np.std(noisy) == pytest.approx(0.05, rel=0.05)
    assert np.all(randomized_lidar(LIDAR, {}).measure(truth, rng) == 5.0)  # nominal: exact


def env(*ranges: str):
    return f1exp.make_env("track=oval", "sim=single_track", "env.lidar.noise_std=0", *ranges)


def test_latency_delays_the_response_by_exactly_k_steps():
    k = 2
    late = env(f"+randomize.ranges.latency_steps=[{k},{k}]")
    prompt = env()
    late.reset(seed=0)
    prompt.reset(seed=0)
    rng = np.random.default_rng(1)
    actions = [rng.uniform(-1, 1, 2) for _ in range(40)]
    idle = np.array(prompt.actions.idle_action())
    late_poses = [late.step(a)[4]["pose"] for a in actions]
    prompt_poses = [prompt.step(a)[4]["pose"] for a in [idle] * k + actions[:-k]]
    np.testing.assert_allclose(late_poses, prompt_poses, atol=1e-12)
    assert late.reset(seed=0)[1]["domain"] == {"latency_steps": k}


def test_the_env_draws_per_episode_from_its_seed_and_reports_the_draw():
    e = f1exp.make_env("track=oval", "sim=single_track", "randomize=generalist",
                       "sim.kinematic_below=0.8")  # fmt: skip
    first = e.reset(seed=3)[1]["domain"]
    assert set(first) == set(PARAMETERS)
    ranges = group_option("randomize", "generalist").ranges
    for name, value in first.items():
        assert ranges[name][0] <= value <= ranges[name][1], name
    assert e.step(np.zeros(2))[4]["domain"] == first  # every step's info holds it too
    assert e.sim.vehicle == randomized_vehicle(NOMINAL, first)
    assert e.sensor.dropout == first["lidar_dropout"] and e.delay.steps == first["latency_steps"]
    second = e.reset()[1]["domain"]
    assert second != first  # a new episode, a new car
    assert e.reset(seed=3)[1]["domain"] == first  # the seed fixes it


def test_no_randomisation_draws_no_random_numbers():
    rng = np.random.default_rng(5)
    assert DomainRandomizer({}).sample(rng) == {}
    assert rng.uniform() == np.random.default_rng(5).uniform()


@pytest.mark.parametrize(
    ("ranges", "message"),
    [
        ({"friction_scale": [1.2, 0.8]}, r"randomize.ranges.friction_scale: low 1.2 > high 0.8"),
        ({"tyre_grip": [0.8, 1.2]}, r"randomize.ranges.tyre_grip: unknown parameter"),
        ({"lidar_dropout": [0.0, 1.5]}, r"randomize.ranges.lidar_dropout must lie in"),
        ({"mass_scale": [0.0, 1.0]}, r"randomize.ranges.mass_scale must lie in"),
        ({"latency_steps": [0, 1.5]}, r"randomize.ranges.latency_steps must be whole"),
        ({"top_speed": 8.0}, r"randomize.ranges.top_speed must be \[low, high\]"),
    ],
)
def test_bad_ranges_name_their_key(ranges, message):
    with pytest.raises(ValueError, match=message):
        DomainRandomizer(ranges)


def test_action_delay_holds_the_idle_command_first():
    delay = ActionDelay(2, (0.0, 0.5))
    assert [delay((float(i), 1.0)) for i in range(4)] == [(0.0, 0.5), (0.0, 0.5), (0.0, 1.0),
                                                          (1.0, 1.0)]  # fmt: skip
