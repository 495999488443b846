"""A trained DreamerV3 agent as a `Policy`: one observation at a time, recurrent state kept.

Used by f1exp-eval, the periodic evaluation in training and the ROS 2 driver node.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from f1exp.agents.policy import Policy, PolicyContext


class DreamerPolicy(Policy):
    def __init__(self, agent, device, explore: bool = False) -> None:
        import torch

        self.torch = torch
        self.agent = agent
        self.device = device
        self.explore = explore
        self.reset()

    def reset(self) -> None:
        self.state = self.agent.initial_state(1)
        self.first = True
        self._next_deter = None  # the recurrent update done ahead by prepare()

    def prepare(self) -> None:
        """The next step's recurrent update h_t = f(h_t-1, z_t-1, a_t-1): it needs no
        observation, so a real-time caller runs it while waiting for the next scan."""
        if self._next_deter is None:
            first = self.torch.tensor([self.first], device=self.device)
            self._next_deter = self.agent.policy_core(self.state, first)

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        torch = self.torch
        batch = {
            k: torch.as_tensor(np.asarray(v, np.float32)[None], device=self.device)
            for k, v in obs.items()
        }
        self.prepare()
        deter, self._next_deter = self._next_deter, None
        action, self.state = self.agent.policy_readout(batch, deter, explore=self.explore)
        self.first = False
        return action[0].detach().cpu().numpy().astype(np.float32)

    @classmethod
    def from_checkpoint(cls, context: PolicyContext, path) -> DreamerPolicy:
        """The agent saved by f1exp-train (the checkpoint carries its own config), on
        context.device; refused if it was trained on other observations or actions than
        context.env gives."""
        import gymnasium as gym
        import torch
        from omegaconf import OmegaConf

        from .agent import build_agent
        from .checkpoint import CheckpointError, check_compatible, load_checkpoint

        if path is None:
            raise ValueError("agent=dreamer needs checkpoint=PATH (a file written by f1exp-train)")
        device = torch.device(context.device)
        payload = load_checkpoint(Path(path), map_location=str(device))
        saved = OmegaConf.create(payload["config"])
        keys = ("lidar.beams", "lidar.fov", "lidar.max_range", "lidar.downsample")
        keys += ("action", "speed_scale")
        check_compatible(saved.env, context.env, Path(path), keys=keys, prefix="env.")
        act_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
        agent = build_agent(saved, context.observation_space, act_space, device)
        try:
            agent.load_state_dict(payload["agent"])
        except (RuntimeError, KeyError) as e:
            raise CheckpointError(f"checkpoint {path} does not fit this agent: {e}") from e
        return cls(agent, device)
