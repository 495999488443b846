"""N racing envs stepped together (in this process, or in worker processes)."""

from __future__ import annotations

from functools import partial

import gymnasium as gym
from omegaconf import DictConfig

from f1exp.envs.factory import build_env


def _make(cfg: DictConfig, seed_offset: int):
    env = build_env(cfg)
    env.action_space.seed(int(cfg.seed) + seed_offset)
    return env


def make_vector_env(cfg: DictConfig, num_envs: int, workers: str) -> gym.vector.VectorEnv:
    """Gymnasium vector env with next-step autoreset: the step after an episode's last step
    returns the new episode's first observation (reward 0), which is exactly the is_first
    convention of the replay buffer.

    workers = "none" steps every env in this process; "process" gives each its own process
    (shared-memory observations), for multi-core machines.
    """
    fns = [partial(_make, cfg, i) for i in range(num_envs)]
    mode = gym.vector.AutoresetMode.NEXT_STEP
    if workers == "none":
        return gym.vector.SyncVectorEnv(fns, autoreset_mode=mode)
    if workers == "process":
        return gym.vector.AsyncVectorEnv(
            fns, shared_memory=True, context="spawn", autoreset_mode=mode
        )
    raise ValueError(f"trainer.workers must be 'none' or 'process', got {workers!r}")
