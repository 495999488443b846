"""sim=mujoco against closed forms: kinematic turning radius, acceleration limits, wall stops,
exact resets, the steering rate limit, and LiDAR ranges in a circular arena.

Every backend here comes from conf/sim/mujoco.yaml (the shipped numbers) and conf/vehicle.
"""

import math

import numpy as np
import pytest
from hydra.utils import instantiate

from f1exp.config import group_option
from f1exp.sensors.lidar import LidarSensor

LIDAR = LidarSensor(1080, 4.7, 30.0, min_range=0.0, noise_std=0.0, offset=0.275)
# An annulus road: centerline radius 6 m, 8 m wide (walls at r = 2 m and r = 10 m).
ARENA = {"straight_length": 0.0, "radius": 6.0, "width": 8.0}


def track(**overrides):
    cfg = group_option("track", "oval")
    cfg.update(overrides)
    return instantiate(cfg)


@pytest.fixture(scope="module")
def vehicle():
    return instantiate(group_option("vehicle", "f1tenth"))


def backend(the_track, vehicle, **overrides):
    cfg = group_option("sim", "mujoco")
    cfg.update(overrides)
    return instantiate(cfg)(track=the_track, vehicle=vehicle, lidar=LIDAR)


@pytest.fixture(scope="module")
def arena_sim(vehicle):
    return backend(track(**ARENA), vehicle)


def fit_circle(xy):
    """Least-squares circle (x - a)^2 + (y - b)^2 = r^2 (Kasa fit): radius."""
    A = np.c_[2 * xy, np.ones(len(xy))]
    a, b, c = np.linalg.lstsq(A, (xy**2).sum(axis=1), rcond=None)[0]
    return math.sqrt(c + a * a + b * b)


@pytest.mark.parametrize("steer, speed", [(0.2, 1.0), (-0.4, 1.0), (0.3, 0.5)])
def test_low_speed_turning_radius_is_kinematic(arena_sim, vehicle, steer, speed):
    sim = arena_sim
    sim.reset(np.array([0.0, -6.0, 0.0]))
    xy = np.array([sim.step(steer, speed).pose[:2] for _ in range(int(6.0 / sim.control_dt))])
    radius = fit_circle(xy[len(xy) // 2 :])  # steady state: the second half
    want = vehicle.wheelbase / math.tan(abs(steer))  # 0.3302 / tan(0.2) = 1.6289 m
    assert radius == pytest.approx(want, rel=0.01)
    assert not sim.collision


def test_straight_acceleration_respects_a_max_and_reaches_the_target(arena_sim, vehicle):
    sim, target = arena_sim, 3.0
    start = np.array([0.0, -8.0, 0.0])  # heading +x, 2 m from the outer wall at most
    sim.reset(start)
    speeds = [0.0] + [sim.step(0.0, target).speed for _ in range(int(1.5 / sim.control_dt))]
    accel = np.diff(speeds) / sim.control_dt
    assert accel.max() <= vehicle.a_max * 1.001
    assert accel.max() >= 0.9 * vehicle.a_max  # the limit, not the P gain, sets the start
    assert speeds[-1] == pytest.approx(target, rel=0.01)
    assert abs(sim.state.y - start[1]) < 1e-3 and abs(sim.state.yaw) < 1e-3  # straight


def test_power_limit_above_v_switch(vehicle):
    sim = backend(track(straight_length=60.0), vehicle)
    v0 = 10.0
    sim.reset(sim.track.pose_at(-25.0), speed=v0)
    speeds = [v0] + [sim.step(0.0, 15.0).speed for _ in range(10)]
    accel = np.diff(speeds) / sim.control_dt
    limit = vehicle.a_max * vehicle.v_switch / np.array(speeds[:-1])
    assert np.all(accel <= limit * 1.001)
    assert accel[0] >= 0.9 * limit[0]


def test_car_stops_at_a_wall_and_collision_is_flagged(vehicle):
    oval = track()  # bottom straight at y = -5, outer wall at y = -6.1
    sim = backend(oval, vehicle)
    sim.reset(np.array([0.0, -5.0, -math.pi / 2]))  # facing the outer wall
    nose = 0.5 * vehicle.length + vehicle.body_offset  # base_link to the front face
    flags = []
    for _ in range(50):
        sim.step(0.0, 2.0)
        flags.append(sim.collision)
    first = flags.index(True)
    gap = 6.1 - 5.0 - nose  # m to the wall at the start
    # Not before covering the gap at the 2 m/s target, nor long after (0.2 s of accelerating).
    assert gap / 2.0 <= (first + 1) * sim.control_dt <= gap / 2.0 + 0.3
    assert all(flags[first:])  # still pressed against the wall
    front = -sim.state.y + nose
    assert front == pytest.approx(6.1, abs=0.01)  # stopped at the wall face, within 1 cm
    assert abs(sim.state.speed) < 0.05


def test_reset_places_the_pose_exactly_at_rest(arena_sim):
    sim = arena_sim
    for pose in ([0.0, -6.0, 0.0], [3.2, 4.1, 2.5], [-5.0, -1.0, -3.0]):
        s = sim.reset(np.array(pose))
        np.testing.assert_allclose(s.pose, pose, atol=1e-12)
        assert s.speed == 0.0 and s.steer == 0.0 and s.yaw_rate == 0.0
        assert not sim.collision
    s = sim.reset(np.array([0.0, -6.0, 0.5]), speed=2.0)
    assert s.speed == pytest.approx(2.0, abs=1e-12)


def test_steering_rate_limit(arena_sim, vehicle):
    sim = arena_sim
    sim.reset(np.array([0.0, -6.0, 0.0]))
    angles = [0.0]
    for target in [vehicle.s_max] * 10 + [vehicle.s_min] * 10:
        angles.append(sim.step(target, 0.5).steer)
    rate = np.abs(np.diff(angles)) / sim.control_dt
    # The limit holds on the servo's target; the knuckles follow within 0.1 %.
    assert rate.max() <= vehicle.sv_max * 1.01
    assert rate.max() >= 0.95 * vehicle.sv_max  # and it is the limit that binds
    assert angles[10] == pytest.approx(vehicle.s_max, abs=1e-3)  # no overshoot, settled
    assert angles[20] == pytest.approx(vehicle.s_min, abs=1e-3)
    assert max(angles) <= vehicle.s_max + 1e-3


def ray_circle(origin, directions, radius):
    """Nearest positive distance along each direction to a circle about the origin (or inf)."""
    b = directions @ origin
    disc = b**2 - (origin @ origin - radius**2)
    root = np.sqrt(np.maximum(disc, 0))
    t = np.where(-b - root > 0, -b - root, -b + root)
    return np.where((disc >= 0) & (t > 0), t, np.inf)


def test_scan_in_the_arena_matches_the_circles(arena_sim):
    sim = arena_sim
    pose = np.array([0.5, -6.0, 0.8])
    sim.reset(pose)
    got = sim.scan()
    origin = pose[:2] + LIDAR.offset * np.array([np.cos(pose[2]), np.sin(pose[2])])
    a = pose[2] + LIDAR.angles()
    d = np.stack([np.cos(a), np.sin(a)], axis=1)
    want = np.minimum(ray_circle(origin, d, 2.0), ray_circle(origin, d, 10.0))
    # Track walls are polygons of 0.25 m spacing: within 1 cm of the circles (sagitta 8 mm).
    np.testing.assert_allclose(got, np.minimum(want, LIDAR.max_range), atol=0.01)


def test_bad_config_is_named(vehicle):
    arena = track(**ARENA)
    with pytest.raises(ValueError, match="whole multiple of sim.timestep"):
        backend(arena, vehicle, control_dt=0.041)
    with pytest.raises(ValueError, match="sim.lidar_height"):
        backend(arena, vehicle, lidar_height=0.5)
