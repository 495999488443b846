import numpy as np
import pytest

import f1exp
from f1exp.agents.build import build_policy
from f1exp.config import compose
from f1exp.evaluation import evaluation_config, run_episode


def test_ftg_steers_toward_the_open_side():
    cfg = compose(["agent=ftg"])
    env = f1exp.make_env("track=oval")
    policy = build_policy(cfg, env.observation_space)
    n = env.observation_space["lidar"].shape[0]
    lidar = np.full(n, 2.0 / 30.0, np.float32)
    lidar[n // 2 :] = 1.0  # open to the left (high-index beams), wall close on the right
    obs = {
        "lidar": lidar,
        "speed": np.zeros(1),
        "steering": np.zeros(1),
        "prev_action": np.zeros(2),
    }
    assert policy.act(obs)[0] > 0.2
    lidar = lidar[::-1].copy()
    assert policy.act({**obs, "lidar": lidar})[0] < -0.2
    env.close()


def test_ftg_laps_the_oval_without_collision():
    cfg = evaluation_config(compose(["agent=ftg", "track=oval", "eval.laps=1"]))
    from f1exp.envs.factory import build_env

    env = build_env(cfg)
    result = run_episode(env, build_policy(cfg, env.observation_space), seed=0)
    assert result.laps == 1 and not result.collision
    assert result.progress == pytest.approx(1.0, abs=0.05)
    env.close()
