"""The DreamerV3 weights shipped in experiments/results/ (the generalist, its head-to-head
fine-tune, that one's MuJoCo fine-tune and that one's fine-tune on both simulators, all under
the generalist's contract) load and drive as the README says."""

from pathlib import Path

import numpy as np
import pytest

import f1exp
from f1exp.agents.build import build_policy
from f1exp.config import REPO_ROOT, compose

RESULTS = Path(REPO_ROOT) / "experiments" / "results"
SHIPPED = [
    RESULTS / name / "agent.pt"
    for name in ("generalist", "head_to_head", "head_to_head_mujoco", "sim_mix")
]


@pytest.mark.parametrize("agent", SHIPPED, ids=lambda p: p.parent.name)
def test_the_shipped_weights_are_weights_only_and_drive_a_lap_start(agent):
    import torch

    if not agent.is_file():
        pytest.skip(f"{agent} is not in this checkout")
    payload = torch.load(agent, weights_only=True)
    assert "optimizer" not in payload["agent"] and "replay" not in payload
    overrides = ["experiments=generalist", "agent=dreamer", f"checkpoint={agent}",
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
