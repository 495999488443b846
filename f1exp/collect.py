"""Acting in the training envs: one batched policy call for N envs, every step into the replay.

Replay convention (as danijar/dreamerv3): step t stores obs_t, the reward that arrived with
obs_t, is_first_t, is_terminal_t, and the action chosen at obs_t. The env that ended its episode
at step t resets on step t + 1 (next-step autoreset) and its obs there is marked is_first.
"""

from __future__ import annotations

import numpy as np
from omegaconf import DictConfig

from f1exp.agents.policy import Policy


class RandomPolicy(Policy):
    """Uniform random actions, smoothed so the car drives rather than vibrates."""

    def __init__(self, rng: np.random.Generator, smoothing: float) -> None:
        self.rng = rng
        self.smoothing = smoothing
        self.reset()

    def reset(self) -> None:
        self.action = np.zeros(2, dtype=np.float32)

    def act(self, obs):
        target = self.rng.uniform(-1.0, 1.0, 2)
        self.action = (self.smoothing * self.action + (1 - self.smoothing) * target).astype(
            np.float32
        )
        return self.action


class NoisyPolicy(Policy):
    """A base policy with Gaussian action noise: diverse prefill data, some of it off-line."""

    def __init__(self, base: Policy, rng: np.random.Generator, std: float) -> None:
        self.base, self.rng, self.std = base, rng, std

    def reset(self) -> None:
        self.base.reset()

    def act(self, obs):
        a = self.base.act(obs) + self.rng.normal(0.0, self.std, 2)
        return np.clip(a, -1.0, 1.0).astype(np.float32)


def prefill_policy(cfg: DictConfig, observation_space):
    """The policy that fills the replay before the agent acts: a factory of one per env."""
    from f1exp.drivers import build_policy

    p = cfg.trainer.prefill
    rng = np.random.default_rng(int(cfg.seed))
    if p.policy == "random":
        return lambda: RandomPolicy(rng, float(p.smoothing))
    if p.policy == "ftg":
        ftg_cfg = cfg.copy()
        ftg_cfg.agent = cfg.trainer.prefill.ftg
        return lambda: NoisyPolicy(build_policy(ftg_cfg, observation_space), rng, float(p.noise))
    raise ValueError(f"trainer.prefill.policy must be 'random' or 'ftg', got {p.policy!r}")


class Collector:
    def __init__(self, envs, agent, replay, device, make_prefill, seed: int) -> None:
        import torch

        self.torch = torch
        self.envs, self.agent, self.replay, self.device = envs, agent, replay, device
        n = envs.num_envs
        self.prefill = [make_prefill() for _ in range(n)]
        self.obs, _ = envs.reset(seed=seed)
        self.reward = np.zeros(n, np.float32)
        self.is_first = np.ones(n, bool)
        self.is_terminal = np.zeros(n, bool)
        self.done = np.zeros(n, bool)  # ended at the last step: resets on the next one
        self.state = agent.initial_state(n)
        self.used_agent = False
        self.ep_return = np.zeros(n)
        self.ep_length = np.zeros(n, int)

    def step(self, use_agent: bool) -> list[dict]:
        """One step of every env; returns the episodes that ended in it."""
        self.send(use_agent)
        return self.receive()

    def send(self, use_agent: bool) -> None:
        """Choose every env's action, store the transition, and start the step: worker envs
        step from here until `receive`, so the trainer can update in between."""
        torch = self.torch
        if use_agent:
            if not self.used_agent:  # the agent takes over mid-episode: start its state afresh
                self.state = self.agent.initial_state(self.envs.num_envs)
                self.used_agent = True
            obs = {k: torch.as_tensor(v, device=self.device) for k, v in self.obs.items()}
            first = torch.as_tensor(self.is_first, device=self.device)
            action, self.state = self.agent.policy(obs, self.state, first, explore=True)
            action = action.detach().cpu().numpy().astype(np.float32)
        else:
            action = np.stack([self._prefill_act(i) for i in range(self.envs.num_envs)])
        self.replay.add(
            {
                **self.obs,
                "action": action,
                "reward": self.reward,
                "is_first": self.is_first,
                "is_terminal": self.is_terminal,
            }
        )
        if hasattr(self.envs, "step_async"):  # worker processes
            self.envs.step_async(action)
        self._action = action

    def receive(self) -> list[dict]:
        """Finish the step begun by `send`; returns the episodes that ended in it."""
        if hasattr(self.envs, "step_wait"):
            obs, reward, terminated, truncated, info = self.envs.step_wait()
        else:
            obs, reward, terminated, truncated, info = self.envs.step(self._action)
        self.is_first = self.done.copy()
        self.is_terminal = np.asarray(terminated, bool)
        self.reward = np.asarray(reward, np.float32)
        self.ep_return += self.reward
        self.ep_length += 1
        self.done = np.asarray(terminated, bool) | np.asarray(truncated, bool)
        self.obs = obs
        finished = []
        for i in np.flatnonzero(self.done):
            finished.append(
                {
                    "return": float(self.ep_return[i]),
                    "length": int(self.ep_length[i]),
                    "progress": float(info["total_progress"][i]),
                    "lap_times": list(info["lap_times"][i]),
                    "collision": bool(info["collision"][i]),
                }
            )
            self.ep_return[i] = 0.0
            self.ep_length[i] = -1  # the reset step that follows is not part of the episode
        return finished

    def _prefill_act(self, i: int) -> np.ndarray:
        if self.is_first[i]:
            self.prefill[i].reset()
        return self.prefill[i].act({k: v[i] for k, v in self.obs.items()})
