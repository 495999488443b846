"""A trained DreamerV3 agent as a `Policy`: one observation at a time, recurrent state kept.

Used by f1exp-eval, the periodic evaluation in training and the ROS 2 driver node. A policy
loaded from a checkpoint runs its per-observation half as a frozen graph (frozen.py): same
numbers, a third of the time per step.

Its random numbers (the latent sample; the action's, when it samples one) come from its own
torch.Generator, seeded by `seed(episode seed)` before each evaluation episode (and with 0 when
built): an episode repeats exactly, whatever else draws from torch's global RNG.

`speed_factor` (agent.policy.speed_factor) drives the actor's target speeds times a factor, a
margin set at deployment: the recurrent state gets the action actually sent, so the world model
filters what the car did.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from f1exp.agents.policy import Policy, PolicyContext
from f1exp.envs.actions import ActionScaler

LATENTS = ("sample", "mode")  # agent.policy.latent
ACTIONS = ("mean", "sample")  # agent.policy.action


class DreamerPolicy(Policy):
    def __init__(
        self,
        agent,
        device,
        explore: bool = False,
        frozen_for=None,
        latent: str = "sample",
        seed: int = 0,
        speed_factor: float = 1.0,
        actions: ActionScaler | None = None,
    ) -> None:
        """`frozen_for`: an observation space, to run the readout as a frozen graph for it
        (only for an agent whose weights no longer change). `explore`: sample the action
        (else the actor's mean); `latent`: `sample` the posterior's latent (the reference) or
        take its `mode` (no random number at all with explore=False). `speed_factor`: the
        target speed sent is the actor's times this (needs `actions`, the action contract)."""
        import torch

        from .agent import PolicyState

        if latent not in LATENTS:
            raise ValueError(f"agent.policy.latent must be one of {LATENTS}, got {latent!r}")
        if not (math.isfinite(speed_factor) and speed_factor > 0):
            raise ValueError(f"agent.policy.speed_factor must be > 0, got {speed_factor!r}")
        if speed_factor != 1.0 and actions is None:
            raise ValueError("agent.policy.speed_factor needs the action contract (actions=)")
        self.speed_factor = float(speed_factor)
        self.actions = actions
        self.torch = torch
        self._state = PolicyState
        self.agent = agent
        self.device = device
        self.explore = explore
        self.sample_latent = latent == "sample"
        self.generator = torch.Generator(device="cpu")  # drawn on the CPU: the same on any device
        self.seed(seed)
        self._uniform_shape = (1, agent.wm.rssm.stoch)
        self._noise_shape = (1, agent.act_dim)
        self._keys = list(agent.wm.encoder.keys)
        self._readout = None
        if frozen_for is not None:
            from .frozen import frozen_readout

            self._readout = frozen_readout(agent, frozen_for, explore, self.sample_latent)
            # what the graph's unused random inputs get (it reads them only when it samples)
            self._unused_uniform = torch.zeros(self._uniform_shape, device=device)
            self._unused_noise = torch.zeros(self._noise_shape, device=device)
        self.reset()

    def seed(self, seed: int) -> None:
        self.generator.manual_seed(int(seed))

    def _draws(self):
        """This step's (uniform, noise) from the policy's generator (None where not drawn)."""
        torch, gen = self.torch, self.generator
        uniform = noise = None
        if self.sample_latent:
            uniform = torch.rand(self._uniform_shape, generator=gen).to(self.device)
        if self.explore:
            noise = torch.randn(self._noise_shape, generator=gen).to(self.device)
        return uniform, noise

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
        uniform, noise = self._draws()
        if self._readout is None:
            batch = {
                k: torch.as_tensor(np.asarray(v, np.float32)[None], device=self.device)
                for k, v in obs.items()
            }
            action, state = self.agent.policy_readout(
                batch, deter, self.explore, uniform, noise, self.sample_latent
            )
            stoch = state.stoch
        else:
            inputs = [
                torch.from_numpy(np.asarray(obs[k], np.float32)[None]).to(self.device)
                for k in self._keys
            ]
            uniform = self._unused_uniform if uniform is None else uniform
            noise = self._unused_noise if noise is None else noise
            with torch.inference_mode():
                action, stoch = self._readout(deter, uniform, noise, *inputs)
        action = self._slowed(action)
        self.state = self._state(deter, stoch, action)
        self.first = False
        return action[0].detach().cpu().numpy().astype(np.float32)

    def _slowed(self, action):
        """`action` with its target speed times speed_factor, in [-1, 1] (itself at 1): the
        contract's mapping (ActionScaler.command, .to_action) on the tensor, so that what the
        state keeps is what is returned, bit for bit."""
        if self.speed_factor == 1.0:
            return action
        a = self.actions
        speed = a.v_min + 0.5 * (action[:, 1] + 1.0) * (a.v_max - a.v_min)
        a1 = 2.0 * (self.speed_factor * speed - a.v_min) / (a.v_max - a.v_min) - 1.0
        return self.torch.stack([action[:, 0], a1.clamp(-1.0, 1.0)], dim=1)

    @classmethod
    def from_checkpoint(
        cls,
        context: PolicyContext,
        path,
        frozen: bool = True,
        latent: str = "sample",
        action: str = "mean",
        actor: str = "raw",
        speed_factor: float = 1.0,
    ) -> DreamerPolicy:
        """The agent saved by f1exp-train (the checkpoint carries its own config), on
        context.device; refused if it was trained under another observation contract than
        context.contract (f1exp-eval, -leaderboard and -drive adopt the checkpoint's first:
        f1exp.evaluation.adoption). `frozen` (agent.policy.frozen): its readout as a frozen
        graph; `latent` (agent.policy.latent): sample | mode; `action` (agent.policy.action):
        the actor's mean or a sample of it; `actor` (agent.policy.actor): the trained actor
        (`raw`) or the moving average of its weights (`ema`, agent.actor_ema); `speed_factor`
        (agent.policy.speed_factor): the actor's target speeds times this."""
        import gymnasium as gym
        import torch
        from omegaconf import OmegaConf

        from f1exp.checkpoint import CheckpointError, load_checkpoint
        from f1exp.sensors.saved_contract import check_contract, checkpoint_contract

        if action not in ACTIONS:
            raise ValueError(f"agent.policy.action must be one of {ACTIONS}, got {action!r}")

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
        try:
            agent = agent.acting_with(actor)
        except ValueError as e:
            raise ValueError(f"checkpoint {path}: {e}") from e
        return cls(
            agent,
            device,
            explore=action == "sample",
            frozen_for=context.observation_space if frozen else None,
            latent=latent,
            speed_factor=speed_factor,
            actions=context.actions,
        )
