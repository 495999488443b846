"""The generalist shipped in experiments/results/generalist/ loads and drives as the README says."""

from pathlib import Path

import numpy as np
import pytest

import f1exp
from f1exp.agents.build import build_policy
from f1exp.config import REPO_ROOT, compose

AGENT = Path(REPO_ROOT) / "experiments" / "results" / "generalist" / "agent.pt"


@pytest.mark.skipif(not AGENT.is_file(), reason="no shipped generalist in this checkout")
def test_the_shipped_generalist_is_weights_only_and_drives_a_lap_start():
    import torch

    payload = torch.load(AGENT, weights_only=True)
    assert "optimizer" not in payload["agent"] and "replay" not in payload
    overrides = ["experiments=generalist", "agent=dreamer", f"checkpoint={AGENT}",
                 "randomize=none", "track=oval", "env.lidar.noise_std=0.0"]  # fmt: skip
    cfg = compose(overrides)
    env = f1exp.make_env(*overrides[:1], *overrides[3:])
    policy = build_policy(cfg, env.observation_space, "cpu")
    obs, info = env.reset(seed=0)
    start = info["total_progress"]
    for _ in range(50):  # 2 s at 25 Hz
        action = policy.act(obs)
        assert action.shape == (2,) and np.all(np.abs(action) <= 1.0)
        obs, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            break
    assert info["total_progress"] > start  # it drives forward
    env.close()
