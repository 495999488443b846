"""What every stable-baselines3 learner shares: the model built for the env's spaces, the policy
it evaluates with, its summary and hyperparameters, and its weights in a checkpoint. The
off-policy (SAC, TD3) and PPO learners add how they collect and when they update."""

from __future__ import annotations

from collections.abc import Mapping

import torch

from .sb3_model import build_model, load_model_state, model_state, param_count
from .sb3_policy import SB3Policy


class SB3Learner:
    def __init__(self, cfg, obs_space, act_space, device) -> None:
        self.name = str(cfg.agent.name)
        self.device = torch.device(device)
        self.model = build_model(cfg, obs_space, act_space, self.device)

    def policy(self) -> SB3Policy:
        return SB3Policy(self.model, self.device)

    def start(self) -> dict[str, str]:
        return {}

    def summary(self) -> str:
        return f"{self.name} (stable-baselines3) parameters: {param_count(self.model):,}"

    def hparams(self) -> dict:
        m = self.model
        return {
            "learning_rate": float(m.learning_rate),
            "batch_size": int(m.batch_size),
            "gamma": float(m.gamma),
        }

    def record(self) -> dict:
        return {}

    def state_dict(self, with_optimizer: bool = True) -> dict:
        return model_state(self.model, with_optimizer)

    def load_state_dict(self, state: Mapping) -> None:
        load_model_state(self.model, state)

    def load_weights(self, state: Mapping) -> None:
        load_model_state(self.model, state, weights_only=True)
