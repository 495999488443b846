"""SingleTrackBackend end to end: pose contract, closed-form manoeuvres, limits, contacts."""

import math

import numpy as np
import pytest
from hydra.utils import instantiate
from omegaconf import OmegaConf

from f1exp.config import group_option
from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.dynamics import GRAVITY

VEHICLE = instantiate(group_option("vehicle", "f1tenth"))
LIDAR = LidarSensor(beams=3, fov=math.pi, max_range=30.0, min_range=0.0, noise_std=0.0,
                    offset=0.275)  # fmt: skip


def oval(**shape):
    return instantiate(OmegaConf.merge(group_option("track", "oval"), shape))


CIRCLE = oval(straight_length=0.0, radius=6.0, width=8.0)
STRAIGHT = oval(straight_length=40.0, radius=5.0, width=2.2)  # s = 0: 20 m of straight


def backend(track, **overrides):
    cfg = OmegaConf.merge(group_option("sim", "single_track"), overrides)
    return instantiate(cfg)(track=track, vehicle=VEHICLE, lidar=LIDAR)


def run(sim, steer, speed, seconds):
    return np.array([sim.step(steer, speed).pose for _ in range(round(seconds / sim.control_dt))])


def fit_circle(xy):
    """Algebraic (Kasa) least-squares circle: x^2 + y^2 + D x + E y + F = 0."""
    a = np.column_stack([xy[:, 0], xy[:, 1], np.ones(len(xy))])
    d, e, f = np.linalg.lstsq(a, -(xy**2).sum(axis=1), rcond=None)[0]
    return math.sqrt(d * d / 4 + e * e / 4 - f)


def test_reset_places_base_link_exactly_and_driving_straight_follows_the_heading():
    sim = backend(STRAIGHT)
    pose = np.array([1.0, -5.2, 0.05])
    assert np.allclose(sim.reset(pose).pose, pose, atol=1e-12)
    poses = run(sim, 0.0, 1.0, 1.0)
    moved = poses[-1, :2] - pose[:2]
    assert np.hypot(*moved) > 0.3
    assert math.atan2(moved[1], moved[0]) == pytest.approx(pose[2], abs=1e-9)


@pytest.mark.parametrize("caster", ["mujoco", "planar"])
def test_scan_starts_at_the_sensor_ahead_of_base_link(caster):
    sim = backend(STRAIGHT, lidar_caster=caster)
    sim.reset(np.array([0.1, -5.0, 0.0]))  # on the bottom straight's centerline, heading +x
    right, _, left = sim.scan()
    # MuJoCo keeps mesh vertices in float32: a few micrometres at 20 m from the origin
    assert (right, left) == pytest.approx((1.1, 1.1), abs=1e-5)
    sim.reset(np.array([0.1, -5.0, math.pi / 2]))  # facing the left wall 1.1 m away
    assert sim.scan()[1] == pytest.approx(1.1 - LIDAR.offset, abs=1e-5)


def test_planar_beams_through_a_wall_vertex_hit_it():
    sim = backend(STRAIGHT, lidar_caster="planar")
    sim.reset(np.array([0.0, -5.0, math.pi / 2]))  # x = 0 is a vertex of the left wall
    assert sim.scan()[1] == pytest.approx(1.1 - LIDAR.offset, abs=1e-12)


def test_low_speed_turning_radius_is_kinematic():
    sim = backend(CIRCLE)
    sim.reset(CIRCLE.pose_at(0.0))
    poses = run(sim, 0.2, 0.3, 20.0)
    radius = fit_circle(poses[50:, :2])  # after the steering and speed transients
    assert radius == pytest.approx(VEHICLE.wheelbase / math.tan(0.2), rel=1e-3)  # 1.63 m
    assert not sim.collision


def test_steady_cornering_yaw_rate_is_the_linear_bicycle_model():
    """Above kinematic_below the ST model holds r = v delta / (L + K v^2) with the understeer
    gradient K = (1/C_Sf - 1/C_Sr) / (mu g) (CommonRoad's normalised cornering stiffness)."""
    sim = backend(CIRCLE)
    sim.reset(CIRCLE.pose_at(0.0))
    v, delta = 2.0, 0.2
    run(sim, delta, v, 6.0)
    p = VEHICLE
    k_us = (1.0 / p.C_Sf - 1.0 / p.C_Sr) / (p.mu * GRAVITY)
    cog_speed, slip = sim._s[3], sim._s[6]  # the model's CoG state (x, y, delta, v, psi, r, beta)
    assert cog_speed == pytest.approx(v, rel=1e-6)  # the speed controller holds the CoG speed
    assert sim.state.speed == pytest.approx(v * math.cos(slip), rel=1e-9)  # along the heading
    assert sim.state.yaw_rate == pytest.approx(v * delta / (p.wheelbase + k_us * v * v), rel=1e-4)


def test_straight_acceleration_is_a_max_then_power_limited():
    sim = backend(STRAIGHT)
    start = STRAIGHT.pose_at(0.0)
    sim.reset(start)
    p = VEHICLE
    t1 = p.v_switch / p.a_max  # reaches v_switch at full acceleration
    c = p.a_max * p.v_switch  # above it: v dv/dt = a_max v_switch

    def expected(t):
        if t <= t1:
            return p.a_max * t, 0.5 * p.a_max * t * t
        w = p.v_switch**2 + 2.0 * c * (t - t1)
        return math.sqrt(w), 0.5 * p.a_max * t1 * t1 + (w**1.5 - p.v_switch**3) / (3.0 * c)

    t = 0.0
    for t_check in (0.4, 2.0):  # the P controller saturates all along (target v_max)
        poses = run(sim, 0.0, p.v_max, t_check - t)
        t = t_check
        v, x = expected(t)
        assert sim.state.speed == pytest.approx(v, abs=2e-3)
        assert poses[-1, 0] - start[0] == pytest.approx(x, abs=2e-3)


def test_braking_at_a_max():
    sim = backend(STRAIGHT)
    sim.reset(STRAIGHT.pose_at(0.0), speed=10.0)
    run(sim, 0.0, 0.0, 0.8)
    assert sim.state.speed == pytest.approx(10.0 - VEHICLE.a_max * 0.8, abs=1e-6)


@pytest.mark.parametrize("delay", [0, 2])
def test_steering_rate_limit_and_delay(delay):
    sim = backend(STRAIGHT, steer_delay_steps=delay)
    sim.reset(STRAIGHT.pose_at(0.0))
    steers = [sim.step(0.3, 0.0).steer for _ in range(4)]
    dt, rate = sim.dt, VEHICLE.sv_max
    t = np.arange(1, 5) * sim.control_dt - delay * dt
    assert steers == pytest.approx(np.minimum(rate * t, 0.3), abs=1e-12)
    # beyond the mechanical limit the wheels stop at s_max
    for _ in range(10):
        steer = sim.step(1.0, 0.0).steer
    assert steer == pytest.approx(VEHICLE.s_max, abs=1e-12)


def test_bang_bang_controller_chatters_within_one_rate_step():
    sim = backend(STRAIGHT, steering={"controller": "bang_bang"})
    sim.reset(STRAIGHT.pose_at(0.0))
    steers = [sim.step(0.3, 0.0).steer for _ in range(20)][5:]
    assert max(abs(s - 0.3) for s in steers) <= VEHICLE.sv_max * sim.dt + 1e-12
    assert max(abs(s - 0.3) for s in steers) > 1e-3  # f1tenth_gym's limit cycle


def test_contact_stops_the_car_at_the_wall():
    sim = backend(STRAIGHT)
    sim.reset(np.array([0.0, -5.0, math.pi / 2]))  # facing the left wall at y = -3.9
    front = VEHICLE.length / 2 + VEHICLE.body_offset  # base_link to the front face
    for _ in range(50):
        state = sim.step(0.0, 2.0)
        if sim.collision:
            break
    assert sim.collision and state.speed == 0.0
    gap = -3.9 - (state.y + front)
    assert -2.0 * sim.dt <= gap <= 0.0  # touching: at most one physics step (at 2 m/s) in
    stuck = sim.step(0.0, 2.0)
    assert sim.collision and abs(stuck.y - state.y) < 0.01
    sim.reset(STRAIGHT.pose_at(0.0))
    assert not sim.collision


def test_control_period_must_be_whole_physics_steps():
    with pytest.raises(ValueError, match="control_dt"):
        backend(STRAIGHT, control_dt=0.045)


def test_a_physics_step_too_long_for_rk4_is_refused():
    # at 0.5 m/s the stiffest lateral mode of the F1TENTH car has eigenvalue about -227 1/s:
    # RK4 needs dt below about 2.79 / 227 = 0.0123 s
    with pytest.raises(ValueError, match="sim.dt=0.02 s is too long"):
        backend(STRAIGHT, dt=0.02)


OPEN = oval(straight_length=0.0, radius=40.0, width=70.0)  # walls 35 m away: open ground


@pytest.mark.parametrize("steer", [0.1, 0.17, 0.3])
def test_saturating_tyres_corner_below_mu_g_where_linear_ones_exceed_it(steer):
    """Holding 7 m/s and a steering angle for 4 s: the circle driven in the last 1.6 s gives
    the lateral acceleration v^2 / R. Friction allows mu g; f1tenth_gym's linear tyres (the
    default) corner far beyond it at the larger angles, saturating ones never do."""
    grip = VEHICLE.mu * GRAVITY
    found = {}
    for tyres in ("linear", "saturating"):
        sim = backend(OPEN, tyres=tyres)
        sim.reset(OPEN.pose_at(0.0), speed=7.0)
        poses = run(sim, steer, 7.0, 4.0)
        found[tyres] = sim.state.speed**2 / fit_circle(poses[-40:, :2])
    assert found["saturating"] <= grip
    if steer >= 0.17:
        assert found["linear"] > 1.5 * grip
