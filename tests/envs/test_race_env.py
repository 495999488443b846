import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import f1exp
from f1exp.envs.race_env import RaceEnv

OVAL = ("track=oval", "sim=mujoco")


@pytest.fixture(scope="module")
def env():
    e = f1exp.make_env(*OVAL, "env.lidar.noise_std=0.0")
    yield e
    e.close()


def test_check_env_passes():
    e = f1exp.make_env(*OVAL)
    check_env(e, skip_render_check=True)
    e.close()


def test_registered_with_gymnasium():
    e = gym.make("f1exp/Race-v0")
    assert isinstance(e.unwrapped, RaceEnv)
    obs, info = e.reset(seed=1)
    assert e.observation_space.contains(obs)
    for key in ("pose", "speed", "scan", "progress", "lap", "lap_times", "collision"):
        assert key in info
    e.close()


def test_reset_pose_is_exact_and_info_contract(env):
    pose = env.track.pose_at(5.0, 0.3)
    obs, info = env.reset(seed=0, options={"pose": pose})
    np.testing.assert_allclose(info["pose"], pose, atol=1e-9)
    assert info["scan"].shape == (env.lidar.beams,)
    assert info["speed"] == pytest.approx(0.0, abs=1e-9)
    assert info["lap"] == 0 and info["lap_times"] == [] and info["collision"] is False
    assert obs["lidar"].shape == (env.lidar.beams // env.contract.scan.downsample,)


def test_fixed_start_is_on_the_centerline_at_s0():
    e = f1exp.make_env(*OVAL, "env.start.mode=fixed")
    _, info = e.reset(seed=0)
    np.testing.assert_allclose(info["pose"], e.track.pose_at(0.0), atol=1e-9)
    e.close()


def test_random_start_is_on_the_centerline_facing_along_it():
    env = f1exp.make_env(*OVAL, "env.start.mode=random")
    starts = []
    for seed in range(5):
        _, info = env.reset(seed=seed)
        s, lateral, heading = env.track.project(info["pose"][:2])
        assert (
            abs(lateral) < 1e-6 and abs(np.angle(np.exp(1j * (info["pose"][2] - heading)))) < 1e-6
        )
        starts.append(s)
    assert np.ptp(starts) > 0.1 * env.track.length
    env.close()


def test_actions_are_denormalised_in_step(env):
    sent = []
    real_step = env.sim.step
    env.sim.step = lambda steer, speed: sent.append((steer, speed)) or real_step(steer, speed)
    try:
        env.reset(seed=0)
        env.step(np.array([1.0, -1.0], np.float32))
        env.step(np.array([-0.5, 1.0], np.float32))
        env.step(np.array([0.0, 0.0], np.float32))
    finally:
        env.sim.step = real_step
    s_max, lo, hi = env.actions.steer_max, env.actions.v_min, env.actions.v_max
    expected = [(s_max, lo), (-0.5 * s_max, hi), (0.0, 0.5 * (lo + hi))]
    np.testing.assert_allclose(np.array(sent), np.array(expected), atol=1e-12)


def test_reward_equals_terms_computed_by_hand(env):
    _, info = env.reset(seed=0)
    s_prev = env.track.project(info["pose"][:2])[0]
    prev_action = np.zeros(2)
    for _ in range(10):
        action = np.array([0.1, 0.5], np.float32)
        _, reward, _, _, info = env.step(action)
        s = env.track.project(info["pose"][:2])[0]
        ds = (s - s_prev + env.track.length / 2) % env.track.length - env.track.length / 2
        expected = 100.0 * ds / env.track.length - 0.01 * np.sum((action - prev_action) ** 2)
        assert reward == pytest.approx(expected, abs=1e-9)
        s_prev, prev_action = s, action


def test_collision_terminates_and_flag_is_set():
    e = f1exp.make_env(*OVAL)
    # Face the outer wall, 1 m away: drive straight into it.
    pose = e.track.pose_at(0.0)
    pose[2] += np.pi / 2 if e.track.w_left[0] > 0 else 0
    e.reset(seed=0, options={"pose": pose})
    for _ in range(100):
        _, reward, terminated, truncated, info = e.step(np.array([0.0, 0.0], np.float32))
        if terminated:
            break
    assert terminated and info["collision"]
    assert reward < -5.0  # the collision penalty
    e.close()


def test_time_limit_truncates():
    e = f1exp.make_env(*OVAL, "env.time_limit=1.0")
    e.reset(seed=0)
    n = 0
    truncated = False
    while not truncated:
        _, _, terminated, truncated, _ = e.step(np.array([0.0, -1.0], np.float32))
        assert not terminated
        n += 1
    assert n == round(1.0 / e.sim.control_dt)
    e.close()


def test_wrong_way_terminates():
    e = f1exp.make_env(*OVAL, "env.wrong_way.distance=1.0")
    pose = e.track.pose_at(10.0)
    pose[2] += np.pi
    e.reset(seed=0, options={"pose": pose})
    for _ in range(200):
        _, _, terminated, _, info = e.step(np.array([0.0, -0.6], np.float32))
        if terminated:
            break
    assert terminated and info["wrong_way"] and not info["collision"]
    assert info["total_progress"] < 0
    e.close()


def test_render_rgb_array_headless():
    e = f1exp.make_env(*OVAL, render_mode="rgb_array")
    e.reset(seed=0)
    e.step(np.zeros(2, np.float32))
    img = e.render()
    assert img.ndim == 3 and img.shape[2] == 3 and img.dtype == np.uint8
    assert img.std() > 0  # not a blank picture
    e.close()


def test_new_random_track_each_episode():
    e = f1exp.make_env("track=random", "env.new_track_each_episode=true")
    e.reset(seed=0)
    a = e.track.centerline.copy()
    e.reset()
    b = e.track.centerline.copy()
    assert a.shape != b.shape or not np.allclose(a, b)
    e.close()


def test_a_new_track_each_episode_rebuilds_a_seedless_track_the_same():
    import f1exp

    env = f1exp.make_env("track=oval", "sim=single_track", "env.new_track_each_episode=true")
    env.reset(seed=0)
    first = env.track.centerline.copy()
    env.reset(seed=1)
    np.testing.assert_array_equal(env.track.centerline, first)
