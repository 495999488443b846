"""A trained DreamerV3 agent as a `Policy`: one observation at a time, recurrent state kept.

Used by f1exp-eval, the periodic evaluation in training and the ROS 2 driver node. A policy
loaded from a checkpoint runs its per-observation half as a frozen graph (frozen.py): same
numbers, a third of the time per step.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from f1exp.agents.policy import Policy, PolicyContext


class DreamerPolicy(Policy):
    def __init__(self, agent, device, explore: bool = False, frozen_for=None) -> None:
        """`frozen_for`: an observation space, to run the readout as a frozen graph for it
        (only for an agent whose weights no longer change)."""
        import torch

        from .agent import PolicyState

        self.torch = torch
        self._state = PolicyState
        self.agent = agent
        self.device = device
        self.explore = explore
        self._keys = list(agent.wm.encoder.keys)
        self._readout = None
        if frozen_for is not None:
            from .frozen import frozen_readout

            self._readout = frozen_readout(agent, frozen_for, explore)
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
        self.prepare()
        deter, self._next_deter = self._next_deter, None
        if self._readout is None:
            batch = {
                k: torch.as_tensor(np.asarray(v, np.float32)[None], device=self.device)
                for k, v in obs.items()
            }
            action, self.state = self.agent.policy_readout(batch, deter, explore=self.explore)
        else:
            inputs = [
                torch.from_numpy(np.asarray(obs[k], np.float32)[None]).to(self.device)
                for k in self._keys
            ]
            with torch.inference_mode():
                action, stoch = self._readout(deter, *inputs)
            self.state = self._state(deter, stoch, action)
        self.first = False
        return action[0].detach().cpu().numpy().astype(np.float32)

    @classmethod
    def from_checkpoint(cls, context: PolicyContext, path, frozen: bool = True) -> DreamerPolicy:
        """The agent saved by f1exp-train (the checkpoint carries its own config), on
        context.device; refused if it was trained under another observation contract than
        context.contract (f1exp-eval, -leaderboard and -drive adopt the checkpoint's first:
        f1exp.evaluation.adoption). `frozen` (agent.policy.frozen): its readout as a frozen
        graph."""
        import gymnasium as gym
        import torch
        from omegaconf import OmegaConf

        from f1exp.checkpoint import CheckpointError, load_checkpoint
        from f1exp.sensors.saved_contract import check_contract, checkpoint_contract

        from .agent import build_agent

        if path is None:
            raise ValueError("agent=dreamer needs checkpoint=PATH (a file written by f1exp-train)")
        device = torch.device(context.device)
        payload = load_checkpoint(Path(path), map_location=str(device))
        saved = OmegaConf.create(payload["config"])
        check_contract(checkpoint_contract(payload, Path(path)), context.contract, Path(path))
        act_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
        agent = build_agent(saved, context.observation_space, act_space, device)
        try:
            agent.load_state_dict(payload["agent"])
        except (RuntimeError, KeyError) as e:
            raise CheckpointError(f"checkpoint {path} does not fit this agent: {e}") from e
        return cls(agent, device, frozen_for=context.observation_space if frozen else None)
