"""DreamerV3 behind the learner protocol (f1exp/learners/protocol.py): the agent, its replay of
sequences and the train ratio that schedules its updates. `agent.learner` in
conf/agent/dreamer.yaml names this class."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import torch

from f1exp.envs.factory import build_actions
from f1exp.learners.protocol import Updates

from .agent import DreamerAgent, param_summary
from .policy import DreamerPolicy
from .replay import Ratio, Replay


class DreamerLearner:
    learns_off_policy = True  # the replay takes every step, the prefill policy's included

    def __init__(self, cfg, obs_space, act_space, device) -> None:
        """`cfg`: the root config (agent, model, encoder; trainer.train_ratio and
        trainer.train_after schedule the updates)."""
        t = cfg.trainer
        self.device = torch.device(device)
        self.agent = DreamerAgent(obs_space, act_space, cfg, self.device)
        self.acting = cfg.agent.policy  # how evaluation drives (latent, action): as f1exp-eval
        self.actions = build_actions(cfg.env)  # for agent.policy.speed_factor
        r = cfg.agent.replay
        self.replay = Replay.from_config(r, obs_space, act_space, int(t.num_envs), int(cfg.seed))
        self.ratio = Ratio(float(t.train_ratio), int(r.batch * r.length))
        self.train_after = int(t.train_after)
        self.train_ratio = float(t.train_ratio)
        self.state = None  # the acting policy's recurrent state, begun at its first act

    def act(self, obs: Mapping[str, np.ndarray], is_first: np.ndarray) -> np.ndarray:
        n = len(is_first)
        if self.state is None:  # the agent takes over mid-episode: its state starts afresh
            self.state = self.agent.initial_state(n)
        obs = {k: torch.as_tensor(v, device=self.device) for k, v in obs.items()}
        first = torch.as_tensor(is_first, device=self.device)
        action, self.state = self.agent.policy(obs, self.state, first, explore=True)
        return action.detach().cpu().numpy().astype(np.float32)

    def observe(self, step: Mapping[str, np.ndarray]) -> None:
        self.replay.add(step)

    def update(self, env_steps: int) -> Updates:
        if len(self.replay) < self.train_after:
            return Updates(0, [])
        metrics = [
            self.agent.train_step(self.replay.sample(self.device))
            for _ in range(self.ratio(env_steps))
        ]
        return Updates(len(metrics), metrics)

    def policy(self) -> DreamerPolicy:
        return DreamerPolicy(
            self.agent.acting_with(str(self.acting.get("actor", "raw"))),
            self.device,
            explore=self.acting.action == "sample",
            latent=str(self.acting.latent),
            speed_factor=float(self.acting.get("speed_factor", 1.0)),
            actions=self.actions,
        )

    def start(self) -> dict[str, str]:
        # agent.compute_dtype: auto probes here, not within the first update's timing
        self.compute = self.agent.resolve_compute()
        return {"compute_dtype": self.compute.line()}

    def summary(self) -> str:
        return param_summary(self.agent)

    def hparams(self) -> dict:
        return {"train_ratio": self.train_ratio, **self.agent.resolve_compute().hparams()}

    def record(self) -> dict:
        return {"compute": self.agent.resolve_compute().state()}  # what auto chose, and why

    def state_dict(self, with_optimizer: bool = True) -> dict:
        return self.agent.state_dict(with_optimizer=with_optimizer)

    def load_state_dict(self, state: Mapping) -> None:
        self.agent.load_state_dict(state)

    def load_weights(self, state: Mapping) -> None:
        weights = {k: v for k, v in state.items() if k != "optimizer"}
        weights.update(updates=0, nonfinite_skips=0)  # a new run counts its own updates
        self.agent.load_state_dict(weights)

    def load_optimizer(self, state: Mapping) -> None:
        """Another run's optimiser state (init_optimizer=true): its moments and update count."""
        self.agent.opt.load_state_dict(state)

    def load_replay(self, state: Mapping) -> None:
        """Another run's replay (init_replay=true), its update schedule left to this run."""
        self.replay.load_state_dict(state["replay"])

    def run_state(self) -> dict:
        return {"replay": self.replay.state_dict(), "ratio": self.ratio.state_dict()}

    def load_run_state(self, state: Mapping) -> None:
        self.replay.load_state_dict(state["replay"])
        self.ratio.load_state_dict(state["ratio"])
