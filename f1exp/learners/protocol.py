"""The learner protocol: what the training loop needs of any learner, and nothing more.

A learner is built from the root config, the env's observation and action spaces and a torch
device (`agent.learner` is a `_partial_` node: `build_learner` completes it). The trainer then
drives it one vector-env step at a time:

    action = learner.act(obs, is_first)     # (N, act_dim) in [-1, 1], exploring
    learner.observe(step)                    # what the envs did, in the step convention below
    done = learner.update(env_steps)         # the updates its own schedule says are due now

and checkpoints it with `state_dict()` (networks, optimisers, counters: the "agent" entry of a
checkpoint; `with_optimizer=False` for best.pt) and `run_state()` (its replay or rollout and its
schedule: what only a continued run needs). `policy()` is the deterministic Policy periodic
evaluation drives with; `load_weights()` takes another run's weights (init_from=).

Step convention (`observe`), one row per env, as danijar/dreamerv3 stores it: step t holds the
observation obs_t (every observation key), the reward that arrived with it, `is_first` (obs_t
begins an episode), `is_terminal` (obs_t ends one by a crash: no value after it), and `action`,
the action chosen at obs_t. An env whose episode ended at step t (terminated or truncated)
resets on step t + 1, whose obs is marked is_first and whose reward is 0; the action chosen at
the final obs is never carried out.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np
from omegaconf import DictConfig

from f1exp.agents.policy import Policy


class Updates(NamedTuple):
    """What one `update` call did: how many updates, and metrics to average into TensorBoard
    (loss/*, train/*, ...), one dict per call of the learner's optimiser loop."""

    count: int
    metrics: list[dict[str, float]]


@runtime_checkable
class Learner(Protocol):
    # Whether transitions it did not choose (the prefill policy's) serve it: an off-policy
    # learner learns from them, an on-policy one (PPO) acts from the first step instead.
    learns_off_policy: bool

    def act(self, obs: Mapping[str, np.ndarray], is_first: np.ndarray) -> np.ndarray:
        """Exploring actions for N envs: obs[k] is (N, ...), is_first (N,) bool."""

    def observe(self, step: Mapping[str, np.ndarray]) -> None:
        """Store one vector-env step (module docstring), every field shaped (N, ...)."""

    def update(self, env_steps: int) -> Updates:
        """Run the updates due after `env_steps` env steps (over all envs)."""

    def policy(self) -> Policy:
        """The current networks as a deterministic Policy (one observation at a time)."""

    def start(self) -> dict[str, str]:
        """Called once before the loop; returns text to log (tag -> line), e.g. a decision it
        made about this machine."""

    def summary(self) -> str:
        """One line for the log: what it is and its parameter counts."""

    def hparams(self) -> dict[str, float | int | str]:
        """Its main settings, for TensorBoard's HParams tab."""

    def record(self) -> dict:
        """What run.json keeps of it (plain values)."""

    def state_dict(self, with_optimizer: bool = True) -> dict: ...

    def load_state_dict(self, state: Mapping) -> None: ...

    def load_weights(self, state: Mapping) -> None:
        """The networks of `state` (another run's state_dict); optimisers and counters stay
        fresh. Raises RuntimeError or KeyError when the networks do not fit."""

    def run_state(self) -> dict:
        """Its replay or rollout and its update schedule (tensors and plain values)."""

    def load_run_state(self, state: Mapping) -> None: ...


def build_learner(cfg: DictConfig, obs_space, act_space, device) -> Learner:
    """The learner `agent.learner` names, for this run's spaces and device."""
    from hydra.utils import instantiate

    node = cfg.agent.get("learner")
    if node is None:
        raise ValueError(f"agent={cfg.agent.get('name')} has no agent.learner: nothing to train")
    learner = instantiate(node)(cfg=cfg, obs_space=obs_space, act_space=act_space, device=device)
    if not isinstance(learner, Learner):
        raise TypeError(
            f"agent.learner: {node.get('_target_')} does not implement the Learner "
            "protocol (f1exp/learners/protocol.py)"
        )
    return learner
