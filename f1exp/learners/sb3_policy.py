"""A stable-baselines3 model's policy network as an f1exp Policy: deterministic, one observation
at a time. What periodic evaluation, f1exp-eval, the leaderboard and f1exp-drive drive with
(`agent.policy` of conf/agent/sac.yaml, ppo.yaml)."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import torch

from f1exp.agents.policy import Policy, PolicyContext
from f1exp.checkpoint import CheckpointError, load_checkpoint
from f1exp.sensors.saved_contract import check_contract, checkpoint_contract

from .sb3_model import build_model, load_model_state


class SB3Policy(Policy):
    def __init__(self, model, device) -> None:
        self.model, self.device = model, torch.device(device)
        space = model.action_space
        self.low, self.high = space.low, space.high

    @torch.inference_mode()
    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        self.model.policy.set_training_mode(False)
        batch = {
            k: torch.as_tensor(np.asarray(v, np.float32)[None], device=self.device)
            for k, v in obs.items()
        }
        action = self.model.policy._predict(batch, deterministic=True)
        # SAC squashes into the box; PPO's Gaussian mean is clipped to it, as SB3's predict does
        return np.clip(action[0].cpu().numpy(), self.low, self.high).astype(np.float32)

    @classmethod
    def from_checkpoint(cls, context: PolicyContext, path) -> SB3Policy:
        """The model saved by f1exp-train (the checkpoint carries its own config), on
        context.device; refused if it was trained on other observations or actions."""
        from omegaconf import OmegaConf

        if path is None:
            raise ValueError("this agent needs checkpoint=PATH (a file written by f1exp-train)")
        device = torch.device(context.device)
        payload = load_checkpoint(Path(path), map_location=str(device))
        saved = OmegaConf.create(payload["config"])
        check_contract(checkpoint_contract(payload, Path(path)), context.contract, Path(path))
        act_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
        model = build_model(saved, context.observation_space, act_space, device, acting_only=True)
        try:
            load_model_state(model, payload["agent"], weights_only=True)
        except (RuntimeError, KeyError) as e:
            raise CheckpointError(f"checkpoint {path} does not fit this agent: {e}") from e
        return cls(model, device)
