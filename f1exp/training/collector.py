"""Acting in the training envs: one batched learner call for N envs, every step to the learner.

Step convention (f1exp/learners/protocol.py, as danijar/dreamerv3): step t holds obs_t, the
reward that arrived with obs_t, is_first_t, is_terminal_t, and the action chosen at obs_t. The
env that ended its episode at step t resets on step t + 1 (next-step autoreset) and its obs
there is marked is_first.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from f1exp.agents.policy import Policy
from f1exp.envs.vector import info_row
from f1exp.evaluation.record import EpisodeResult, episode_record


class Collector:
    """`make_prefill()` gives one prefill policy per env; `send` / `receive` split a step so
    worker envs step while the trainer updates."""

    def __init__(self, envs, learner, make_prefill: Callable[[], Policy], seed: int):
        self.envs, self.learner = envs, learner
        n = envs.num_envs
        self.prefill = [make_prefill() for _ in range(n)]
        self.obs, info = envs.reset(seed=seed)
        self.reward = np.zeros(n, np.float32)
        self.is_first = np.ones(n, bool)
        self.is_terminal = np.zeros(n, bool)
        self.done = np.zeros(n, bool)  # ended at the last step: resets on the next one
        self.infos = [[self._row(info, i)] for i in range(n)]  # each env's episode so far
        self.returns = np.zeros(n)

    def send(self, use_agent: bool) -> None:
        """Choose every env's action, give the step to the learner, and start the step: worker
        envs step from here until `receive`, so the trainer can update in between."""
        if use_agent:
            action = np.asarray(self.learner.act(self.obs, self.is_first), np.float32)
        else:
            action = np.stack([self._prefill_act(i) for i in range(self.envs.num_envs)])
        self.learner.observe(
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

    def receive(self) -> list[EpisodeResult]:
        """Finish the step begun by `send`; returns the records of the episodes that ended."""
        if hasattr(self.envs, "step_wait"):
            obs, reward, terminated, truncated, info = self.envs.step_wait()
        else:
            obs, reward, terminated, truncated, info = self.envs.step(self._action)
        self.is_first = self.done.copy()
        self.is_terminal = np.asarray(terminated, bool)
        self.reward = np.asarray(reward, np.float32)
        self.done = np.asarray(terminated, bool) | np.asarray(truncated, bool)
        self.obs = obs
        finished = []
        for i in range(self.envs.num_envs):
            if self.is_first[i]:  # the autoreset step: the next episode's first info
                self.infos[i], self.returns[i] = [self._row(info, i)], 0.0
                continue
            self.infos[i].append(self._row(info, i))
            self.returns[i] += self.reward[i]
            if self.done[i]:
                finished.append(episode_record(self.infos[i], float(self.returns[i])))
        return finished

    @staticmethod
    def _row(info: dict, i: int) -> dict:
        return info_row(info, i)

    def _prefill_act(self, i: int) -> np.ndarray:
        if self.is_first[i]:
            self.prefill[i].reset()
        return self.prefill[i].act({k: v[i] for k, v in self.obs.items()})
