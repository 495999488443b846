"""f1exp: DreamerV3 agents racing an F1TENTH car from LiDAR.

`f1exp.make_env(*overrides)` builds the racing env from the same Hydra config as the trainer;
importing f1exp registers it with Gymnasium as "f1exp/Race-v0".
`f1exp.make_parallel_env(*overrides)` builds several cars racing on one track (two by default,
race.cars) as a PettingZoo ParallelEnv.
"""

from f1exp.envs import make_env, make_parallel_env

__all__ = ["make_env", "make_parallel_env"]
