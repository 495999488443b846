"""A real learning signal: the world-model loss falls on a fixed batch of recorded env data."""

import numpy as np
import pytest
import torch

from f1exp.agents.build import make_policy, policy_context
from f1exp.config import compose
from f1exp.dreamer import DreamerLearner
from f1exp.envs.vector import make_vector_env
from f1exp.training.collector import Collector

pytestmark = pytest.mark.integration  # a short training: 300 env steps recorded, 40 updates


def test_world_model_loss_falls_on_recorded_driving():
    torch.set_num_threads(1)
    torch.manual_seed(0)
    cfg = compose(
        [
            "experiments=smoke",
            "agent.opt.lr=1e-3",
            "agent.opt.warmup=0",
            "agent.replay.batch=4",
            "agent.replay.length=32",
        ]
    )
    envs = make_vector_env(cfg, 2, "none")
    learner = DreamerLearner(cfg, envs.single_observation_space, envs.single_action_space, "cpu")
    agent, replay = learner.agent, learner.replay
    context = policy_context(cfg, envs.single_observation_space, rng=np.random.default_rng(0))
    collector = Collector(envs, learner, lambda: make_policy(cfg.prefill, context), seed=0)
    for _ in range(150):  # FTG with action noise on the oval: 300 recorded env steps
        collector.send(use_agent=False)
        collector.receive()
    envs.close()
    batch = replay.sample("cpu")
    losses = [agent.train_step(batch)["loss/world_model"] for _ in range(40)]
    first, last = np.mean(losses[:3]), np.mean(losses[-3:])
    assert np.all(np.isfinite(losses))
    assert last < 0.7 * first, f"world-model loss did not fall: {first:.3f} -> {last:.3f}"
