"""stable-baselines3's off-policy learners (SAC, TD3) behind the learner protocol: SB3's
networks, losses and replay buffer; f1exp's loop collects. `agent=sac`, `agent=td3`
(conf/agent/sac.yaml, td3.yaml).

Every step of every env becomes a transition (obs_{t-1}, a_{t-1}, r_t, obs_t, terminal_t) in
SB3's replay, the prefill policy's included; a step that begins an episode closes none (the
action at the final observation is never carried out). A time-limit cut is not terminal: the
critic bootstraps from the final observation. Updates: `updates_per_env_step` gradient steps per
env step over all envs (fractions carried over), once trainer.train_after transitions are
stored.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import torch

from f1exp.learners.protocol import Updates

from .sb3_learner import SB3Learner
from .sb3_model import (
    numpy_rng_state,
    set_numpy_rng_state,
    take_metrics,
)

BUFFER_ARRAYS = ("actions", "rewards", "dones", "timeouts")


class OffPolicyLearner(SB3Learner):
    learns_off_policy = True

    def __init__(self, cfg, obs_space, act_space, device) -> None:
        super().__init__(cfg, obs_space, act_space, device)
        self.rate = float(cfg.agent.updates_per_env_step)
        if self.rate < 0:
            raise ValueError(f"agent.updates_per_env_step must be >= 0, got {self.rate}")
        self.train_after = int(cfg.trainer.train_after)
        self.last = None  # the previous step: (obs, action), per env
        self.stored = 0  # transitions added
        self.seen = 0  # env steps the schedule has counted
        self.due = 0.0  # gradient steps due, the fraction carried over

    def act(self, obs: Mapping[str, np.ndarray], is_first: np.ndarray) -> np.ndarray:
        """SAC samples its policy; a deterministic actor (TD3) explores by the algorithm's
        action noise, one draw per env, as SB3's own collection adds it."""
        action, _ = self.model.policy.predict(dict(obs), deterministic=False)
        noise = self.model.action_noise
        if noise is not None:
            action = action + np.stack([noise() for _ in range(len(action))])
        space = self.model.action_space
        return np.clip(action, space.low, space.high).astype(np.float32)

    def observe(self, step: Mapping[str, np.ndarray]) -> None:
        obs = {k: np.array(step[k], np.float32) for k in self.model.observation_space.spaces}
        if self.last is not None:
            last_obs, last_action = self.last
            buffer = self.model.replay_buffer
            for i in np.flatnonzero(~np.asarray(step["is_first"], bool)):
                buffer.add(
                    {k: v[i : i + 1] for k, v in last_obs.items()},
                    {k: v[i : i + 1] for k, v in obs.items()},
                    last_action[i : i + 1],
                    np.asarray(step["reward"][i : i + 1], np.float32),
                    np.asarray(step["is_terminal"][i : i + 1], np.float32),
                    [{}],
                )
                self.stored += 1
        self.last = (obs, np.array(step["action"], np.float32))

    def update(self, env_steps: int) -> Updates:
        new, self.seen = env_steps - self.seen, env_steps
        if self.stored < self.train_after:
            return Updates(0, [])
        self.due += new * self.rate
        steps = int(self.due)
        if steps == 0:
            return Updates(0, [])
        self.due -= steps
        self.model.train(gradient_steps=steps, batch_size=int(self.model.batch_size))
        return Updates(steps, [take_metrics(self.model)])

    def hparams(self) -> dict:
        return {**super().hparams(), "updates_per_env_step": self.rate}

    def run_state(self) -> dict:
        """SB3's replay (its filled part), the last step and the schedule."""
        b = self.model.replay_buffer
        n = b.buffer_size if b.full else b.pos

        def filled(array):
            return torch.from_numpy(np.ascontiguousarray(array[:n]))

        last_obs, last_action = self.last if self.last is not None else ({}, None)
        return {
            "observations": {k: filled(v) for k, v in b.observations.items()},
            "next_observations": {k: filled(v) for k, v in b.next_observations.items()},
            **{name: filled(getattr(b, name)) for name in BUFFER_ARRAYS},
            "pos": int(b.pos),
            "full": bool(b.full),
            "last_obs": {k: torch.from_numpy(v) for k, v in last_obs.items()},
            "last_action": None if last_action is None else torch.from_numpy(last_action),
            "stored": self.stored,
            "seen": self.seen,
            "due": self.due,
            "numpy_rng": numpy_rng_state(),
        }

    def load_run_state(self, state: Mapping) -> None:
        b = self.model.replay_buffer
        n = len(state["rewards"])
        if n > b.buffer_size:
            raise ValueError(
                f"the checkpoint's replay holds {n} transitions, more than this run's "
                f"agent.algorithm.buffer_size={b.buffer_size}"
            )
        for key, value in state["observations"].items():
            b.observations[key][:n] = value.numpy()
        for key, value in state["next_observations"].items():
            b.next_observations[key][:n] = value.numpy()
        for name in BUFFER_ARRAYS:
            getattr(b, name)[:n] = state[name].numpy()
        b.pos, b.full = int(state["pos"]), bool(state["full"])
        if state["last_action"] is not None:
            obs = {k: v.numpy() for k, v in state["last_obs"].items()}
            self.last = (obs, state["last_action"].numpy())
        self.stored, self.seen = int(state["stored"]), int(state["seen"])
        self.due = float(state["due"])
        set_numpy_rng_state(state["numpy_rng"])
