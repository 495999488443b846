"""The racing environment, registered with Gymnasium as f1exp/Race-v0, and the multi-car
ParallelEnv (make_parallel_env)."""

import gymnasium as gym

from f1exp.envs.factory import build_env, make_env
from f1exp.envs.multi_car import MultiCarEnv, make_parallel_env
from f1exp.envs.race_env import RaceEnv

if "f1exp/Race-v0" not in gym.registry:
    gym.register(id="f1exp/Race-v0", entry_point="f1exp.envs.factory:make_env")

__all__ = ["MultiCarEnv", "RaceEnv", "build_env", "make_env", "make_parallel_env"]
