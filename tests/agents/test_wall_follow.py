"""The seed's PID wall follower on analytic scans of a straight wall: the wall's distance and
angle from two beams, the PID's sign, the speed bands, NaN and inf beams."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from f1exp.agents.build import build_policy
from f1exp.config import compose
from f1exp.sensors.observation import ObservationContract


@functools.lru_cache
def _built(*overrides):
    # downsample 1: every beam observed, so ranges are exact at the beams' own angles
    cfg = compose(["agent=wall_follow", "env.lidar.downsample=1", *overrides])
    space = ObservationContract.from_env(cfg.env).observation_space()
    return cfg, build_policy(cfg, space)


def policy_for(*overrides):
    cfg, policy = _built(*overrides)
    policy.reset()  # built once per settings (composing is the slow part), fresh state each time
    return cfg, policy


def wall_scan(policy, distance, yaw, side=-1.0):
    """Ranges to the straight wall y = side x distance from a sensor at the origin heading yaw
    (inf where a beam runs parallel to or away from it)."""
    angles = yaw + policy.angles
    toward = side * np.sin(angles) > 1e-9
    r = np.full(len(angles), np.inf)
    r[toward] = distance / (side * np.sin(angles[toward]))
    return r


def obs(policy, ranges):
    r = np.nan_to_num(ranges, nan=policy.max_range, posinf=policy.max_range)
    return {"lidar": (np.minimum(r, policy.max_range) / policy.max_range).astype(np.float32)}


@pytest.mark.parametrize("yaw", [-0.3, -0.1, 0.0, 0.15, 0.3])
@pytest.mark.parametrize("distance", [0.6, 1.1, 1.8])
def test_error_is_the_wanted_distance_minus_the_one_ahead(yaw, distance):
    """Heading yaw away from a right wall at perpendicular distance d: the two beams find the
    wall's angle alpha = yaw, so the distance lookahead L ahead is d + L sin(yaw)."""
    cfg, policy = policy_for()
    p = cfg.agent.policy
    ranges = wall_scan(policy, distance, yaw)
    want = p.distance - (distance + p.lookahead * math.sin(yaw))
    # beams sit 4.7 / 1079 rad apart: the nearest one to 90 deg is within half of that
    assert policy.error(ranges) == pytest.approx(want, abs=0.01)


def test_pid_steers_away_from_a_near_wall_and_back_to_a_far_one():
    cfg, policy = policy_for("agent.policy.kd=0.0")
    near = policy.actions.to_command(policy.act(obs(policy, wall_scan(policy, 0.9, 0.0))))
    policy.reset()
    far = policy.actions.to_command(policy.act(obs(policy, wall_scan(policy, 1.3, 0.0))))
    assert near[0] == pytest.approx(cfg.agent.policy.kp * 0.2, rel=0.02)  # left, away
    assert far[0] == pytest.approx(-cfg.agent.policy.kp * 0.2, rel=0.02)  # right, towards
    _, left = policy_for("agent.policy.side=left", "agent.policy.kd=0.0")
    steer, _ = left.actions.to_command(left.act(obs(left, wall_scan(left, 0.9, 0.0, side=1.0))))
    assert steer == pytest.approx(-near[0], rel=0.02)  # mirrored


def test_speed_falls_in_bands_of_the_steering_angle():
    cfg, policy = policy_for("agent.policy.kd=0.0")
    p = cfg.agent.policy
    # error e steers kp e: 0.05 rad, 0.25 rad, full lock
    for error, band in ((0.05, 0), (0.25, 1), (2.0, 2)):
        policy.reset()
        ranges = wall_scan(policy, p.distance - error, 0.0)
        _, speed = policy.actions.to_command(policy.act(obs(policy, ranges)))
        assert speed == pytest.approx(p.speeds[band])


def test_derivative_and_integral_terms():
    cfg, policy = policy_for("agent.policy.kp=0.0", "agent.policy.ki=2.0", "agent.policy.kd=0.0")
    dt = cfg.agent.policy.dt
    for k in range(1, 4):
        steer, _ = policy.actions.to_command(policy.act(obs(policy, wall_scan(policy, 1.0, 0.0))))
        assert steer == pytest.approx(2.0 * 0.1 * dt * k, rel=0.02)  # the integral of 0.1 m
    cfg, policy = policy_for("agent.policy.kp=0.0", "agent.policy.kd=0.05")
    policy.act(obs(policy, wall_scan(policy, 1.1, 0.0)))
    steer, _ = policy.actions.to_command(policy.act(obs(policy, wall_scan(policy, 1.0, 0.0))))
    assert steer == pytest.approx(0.05 * 0.1 / cfg.agent.policy.dt, rel=0.02)


def test_nan_and_inf_beams_read_as_the_range():
    _, policy = policy_for()
    ranges = wall_scan(policy, 1.0, 0.0)
    ranges[np.argmin(np.abs(policy.angles + math.pi / 2))] = np.nan
    assert policy.get_range(ranges, -math.pi / 2) == policy.max_range
    ranges[:] = np.inf
    assert policy.get_range(ranges, -math.pi / 2) == policy.max_range
    ranges[:] = -1.0
    assert policy.get_range(ranges, -math.pi / 2) == 0.0
    action = policy.act({"lidar": np.full(1080, np.nan, np.float32)})
    assert np.all(np.isfinite(action)) and np.all(np.abs(action) <= 1.0)
