"""Lap counting on a scripted drive: a pure-pursuit controller follows the centerline."""

import numpy as np
import pytest

import f1exp

WHEELBASE = 0.3302  # m, F1TENTH (REFERENCE.md)


def pure_pursuit(env, info, lookahead=1.5, speed=3.0):
    s, _, _ = env.track.project(info["pose"][:2])
    target = env.track.pose_at((s + lookahead) % env.track.length)[:2]
    x, y, yaw = info["pose"]
    dx, dy = target - [x, y]
    local_y = -np.sin(yaw) * dx + np.cos(yaw) * dy
    curvature = 2 * local_y / (dx * dx + dy * dy)
    return env.actions.to_action(np.arctan(WHEELBASE * curvature), speed)


def test_two_scripted_laps_are_counted_with_their_times():
    env = f1exp.make_env("track=oval", "env.max_laps=2", "env.lidar.noise_std=0.0")
    _, info = env.reset(seed=0)
    positions, times = [info["pose"][:2]], [0.0]
    terminated = truncated = False
    while not (terminated or truncated):
        _, _, terminated, truncated, info = env.step(pure_pursuit(env, info))
        positions.append(info["pose"][:2])
        times.append(info["time"])
    assert not terminated and truncated  # ended by max_laps, not a crash
    assert info["lap"] == 2
    # Independent truth: unwrap the projected arc length of the recorded positions and find when
    # it passes one and two track lengths.
    s = np.array([env.track.project(p)[0] for p in positions])
    ds = (np.diff(s) + env.track.length / 2) % env.track.length - env.track.length / 2
    dist = np.concatenate([[0.0], np.cumsum(ds)])
    crossings = [np.interp(k * env.track.length, dist, times) for k in (1, 2)]
    expected = [crossings[0], crossings[1] - crossings[0]]
    assert info["lap_times"] == pytest.approx(expected, abs=1e-6)
    env.close()
