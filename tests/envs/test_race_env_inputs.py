"""RaceEnv under bad input: every case gets a documented, finite behaviour or a clear error,
and the env stays usable after an error."""

import math

import gymnasium as gym
import numpy as np
import pytest

import f1exp

POSE = [0.0, -5.0, 0.0]  # on the oval's bottom straight, facing along it


@pytest.fixture
def env():
    e = f1exp.make_env("track=oval", "sim=single_track", "env.lidar.noise_std=0")
    yield e
    e.close()


def finite_step(env, action):
    obs, reward, terminated, truncated, info = env.step(np.array(action, np.float32))
    assert math.isfinite(reward)
    assert all(np.isfinite(v).all() for v in obs.values())
    assert all(math.isfinite(v) for v in info["reward_terms"].values())
    return obs, reward, info


@pytest.mark.parametrize("bad", [[np.nan, 0.0], [np.inf, 0.0], [0.0, -np.inf], [np.nan, np.nan]])
def test_non_finite_actions_are_replaced_and_counted(env, bad):
    env.reset(seed=0, options={"pose": POSE})
    obs, _, info = finite_step(env, bad)
    assert info["nonfinite_actions"] == int(np.sum(~np.isfinite(bad)))
    # steering -> straight ahead, speed -> the slowest allowed (a1 = -1 for v_min >= 0)
    expected = [0.0 if not np.isfinite(bad[0]) else bad[0], -1.0 if not np.isfinite(bad[1]) else 0]
    np.testing.assert_array_equal(obs["prev_action"], np.clip(expected, -1, 1))
    # The next step is clean: nothing of the bad action lingers but its (finite) replacement.
    _, _, info = finite_step(env, [0.0, 0.0])
    assert info["nonfinite_actions"] == int(np.sum(~np.isfinite(bad)))
    assert env.reset(seed=0)[1]["nonfinite_actions"] == 0  # counted per episode


def test_out_of_range_actions_are_clipped_before_the_rewards(env):
    env.reset(seed=0, options={"pose": POSE})
    obs, _, info = finite_step(env, [-5.0, 5.0])
    np.testing.assert_array_equal(obs["prev_action"], [-1.0, 1.0])
    # action rate: -weight x |a - a_prev|^2 with a = (-1, 1) clipped and a_prev = (0, 0)
    assert info["reward_terms"]["action_rate"] == pytest.approx(-0.01 * 2.0)


@pytest.mark.parametrize("shape", [(1, 2), (2, 1), (3,), (), (4, 2)])
def test_actions_of_another_shape_are_refused(env, shape):
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(2,\)"):
        env.step(np.zeros(shape, np.float32))
    finite_step(env, [0.0, 0.0])  # still usable


@pytest.mark.parametrize(
    ("options", "names"),
    [
        ({"pose": [np.nan, -5.0, 0.0]}, "'pose'.*finite"),
        ({"pose": [100.0, 100.0, 0.0]}, "'pose'.*off the road"),
        ({"pose": [0.0, -5.0]}, "'pose'.*shape"),
        ({"pos": POSE}, r"unknown reset option.*'pos'"),
        ({"speed": np.nan}, r"'speed'.*\[0, 20.0\]"),
        ({"speed": -1.0}, r"'speed'.*\[0, 20.0\]"),
        ({"speed": 1e39}, r"'speed'.*vehicle.v_max"),
        ({"speed": "fast"}, "'speed'.*number"),
    ],
)
def test_bad_reset_options_name_the_option_and_leave_the_env_usable(env, options, names):
    with pytest.raises(ValueError, match=names):
        env.reset(seed=0, options=options)
    _, info = env.reset(seed=0, options={"pose": POSE, "speed": 1.0})
    np.testing.assert_allclose(info["pose"], POSE)
    assert info["speed"] == pytest.approx(1.0)
    finite_step(env, [0.0, 0.0])


def test_gym_make_takes_the_config_as_keywords():
    env = gym.make(
        "f1exp/Race-v0", track="oval", sim="single_track", overrides=["env.lidar.beams=540"]
    )
    obs, info = env.reset(seed=0)
    assert env.unwrapped.track.name == "oval"
    assert type(env.unwrapped.sim).__name__ == "SingleTrackBackend"
    assert obs["lidar"].shape == (54,) and info["scan"].shape == (540,)
    env.close()
    with pytest.raises(TypeError, match="overrides"):
        gym.make("f1exp/Race-v0", overrides="env.lidar.beams=540")
