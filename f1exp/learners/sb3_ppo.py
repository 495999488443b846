"""stable-baselines3's PPO behind the learner protocol: SB3's networks, losses and rollout
buffer; f1exp's loop collects. `agent=ppo` (conf/agent/ppo.yaml).

Each env's decisions form a stream of rows (obs, action, value, log-prob, reward). The row at
an episode's final observation is dropped when the next episode begins (its action is never
carried out); a time-limit cut adds gamma x V(final observation) to the last row's reward, as
SB3 does for timeouts, and a crash adds nothing. Once `n_steps` rows per env are complete
(n_steps x N in all), the streams go one after another into one SB3 rollout buffer, each
stream's last row bootstrapped from the value of the decision still waiting for its reward, and
SB3's `train()` runs its epochs over it. Only its own actions serve it (learns_off_policy is
false: the trainer skips the prefill).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import torch

from f1exp.learners.protocol import Updates

from .sb3_learner import SB3Learner
from .sb3_model import (
    numpy_rng_state,
    set_numpy_rng_state,
    take_metrics,
)


@dataclass
class Row:
    obs: dict[str, np.ndarray]
    action: np.ndarray  # as sampled (unclipped): what the log-prob is of
    value: float
    log_prob: float
    reward: float | None = None  # None: its outcome has not arrived yet
    terminal_next: bool = False  # the next observation is a crash: no value after it
    closed: bool = False  # the episode ended after it (its bootstrap, if any, is in reward)

    FIELDS = ("value", "log_prob", "reward", "terminal_next", "closed")


class PPOLearner(SB3Learner):
    learns_off_policy = False

    def __init__(self, cfg, obs_space, act_space, device) -> None:
        super().__init__(cfg, obs_space, act_space, device)
        self.obs_space, self.act_space = obs_space, act_space
        self.num_envs = int(cfg.trainer.num_envs)
        self.rollout = int(self.model.n_steps) * self.num_envs  # complete rows per update
        self.streams: list[list[Row]] = [[] for _ in range(self.num_envs)]
        self.pending = None  # what act() chose this step: (obs, action, value, log_prob)

    def act(self, obs: Mapping[str, np.ndarray], is_first: np.ndarray) -> np.ndarray:
        from stable_baselines3.common.utils import obs_as_tensor

        policy = self.model.policy
        policy.set_training_mode(False)
        with torch.no_grad():
            actions, values, log_probs = policy(obs_as_tensor(dict(obs), self.device))
        actions = actions.cpu().numpy()
        obs = {k: np.array(v, np.float32) for k, v in obs.items()}
        self.pending = (obs, actions, values.cpu().numpy().ravel(), log_probs.cpu().numpy())
        return np.clip(actions, self.act_space.low, self.act_space.high).astype(np.float32)

    def observe(self, step: Mapping[str, np.ndarray]) -> None:
        if self.pending is None:
            raise RuntimeError("PPO learns from its own actions only: act() before observe()")
        gamma = float(self.model.gamma)
        obs, actions, values, log_probs = self.pending
        for i, rows in enumerate(self.streams):
            if rows and rows[-1].reward is None:  # the last decision's outcome arrives now
                if step["is_first"][i]:  # it was at a final observation: never carried out
                    final = rows.pop()
                    if rows and not rows[-1].closed:
                        if not rows[-1].terminal_next:  # a time-limit cut: bootstrap
                            rows[-1].reward += gamma * final.value
                        rows[-1].closed = True
                else:
                    rows[-1].reward = float(step["reward"][i])
                    rows[-1].terminal_next = bool(step["is_terminal"][i])
            row_obs = {k: v[i] for k, v in obs.items()}
            rows.append(Row(row_obs, actions[i], float(values[i]), float(log_probs[i])))
        self.pending = None

    def _complete(self) -> int:
        return sum(sum(r.reward is not None for r in rows) for rows in self.streams)

    def update(self, env_steps: int) -> Updates:
        if self._complete() < self.rollout:
            return Updates(0, [])
        before = int(self.model._n_updates)
        self.model.rollout_buffer = self._rollout_buffer()
        self.model.train()
        return Updates(int(self.model._n_updates) - before, [take_metrics(self.model)])

    def _rollout_buffer(self):
        """The complete rows of every stream, one stream after another, with their returns and
        advantages; the streams keep only the decision still waiting for its reward."""
        from stable_baselines3.common.buffers import DictRolloutBuffer

        m, gamma = self.model, float(self.model.gamma)
        buffer = DictRolloutBuffer(
            self._complete(),
            self.obs_space,
            self.act_space,
            self.device,
            gae_lambda=float(m.gae_lambda),
            gamma=gamma,
            n_envs=1,
        )
        for k, rows in enumerate(self.streams):
            waiting = rows[-1] if rows and rows[-1].reward is None else None
            done = rows[:-1] if waiting is not None else rows
            if done and not done[-1].closed and not done[-1].terminal_next and waiting:
                done[-1].reward += gamma * waiting.value  # the rollout cuts it: bootstrap
            for j, row in enumerate(done):
                buffer.add(
                    {key: v[None] for key, v in row.obs.items()},
                    row.action[None],
                    np.array([row.reward], np.float32),
                    np.array([j == 0 or done[j - 1].closed], np.float32),  # no GAE across
                    torch.tensor([row.value]),
                    torch.tensor([row.log_prob]),
                )
            self.streams[k] = [waiting] if waiting is not None else []
        # every stream's last row is bootstrapped above (or ends its episode): nothing after
        buffer.compute_returns_and_advantage(torch.zeros(1), np.ones(1))
        return buffer

    def hparams(self) -> dict:
        m = self.model
        return {**super().hparams(), "n_steps": int(m.n_steps), "n_epochs": int(m.n_epochs)}

    def run_state(self) -> dict:
        """The rollout collected so far, per env, as tensors (a reward of NaN: not arrived)."""
        streams = []
        for rows in self.streams:
            stream = {"obs": {k: torch.from_numpy(np.stack([r.obs[k] for r in rows]))
                              for k in self.obs_space.spaces} if rows else {}}  # fmt: skip
            stream["action"] = (
                torch.from_numpy(np.stack([r.action for r in rows])) if rows else None
            )
            for name in Row.FIELDS:
                values = [np.nan if getattr(r, name) is None else getattr(r, name) for r in rows]
                stream[name] = torch.tensor(values, dtype=torch.float64)
            streams.append(stream)
        return {"streams": streams, "numpy_rng": numpy_rng_state()}

    def load_run_state(self, state: Mapping) -> None:
        if len(state["streams"]) != self.num_envs:
            raise ValueError(
                f"the checkpoint's rollout has {len(state['streams'])} env streams, this run "
                f"trainer.num_envs={self.num_envs}"
            )
        for k, stream in enumerate(state["streams"]):
            rows = []
            for j in range(len(stream["value"])):
                reward = float(stream["reward"][j])
                row = Row(
                    obs={key: v[j].numpy() for key, v in stream["obs"].items()},
                    action=stream["action"][j].numpy(),
                    value=float(stream["value"][j]),
                    log_prob=float(stream["log_prob"][j]),
                    reward=None if np.isnan(reward) else reward,
                    terminal_next=bool(stream["terminal_next"][j]),
                    closed=bool(stream["closed"][j]),
                )
                rows.append(row)
            self.streams[k] = rows
        set_numpy_rng_state(state["numpy_rng"])
