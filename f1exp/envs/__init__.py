"""The racing environment, registered with Gymnasium as f1exp/Race-v0."""

import gymnasium as gym

from f1exp.envs.factory import build_env, make_env
from f1exp.envs.race_env import RaceEnv

if "f1exp/Race-v0" not in gym.registry:
    gym.register(id="f1exp/Race-v0", entry_point="f1exp.envs.factory:make_env")

__all__ = ["RaceEnv", "build_env", "make_env"]
