# @package _global_
# Learner comparison: DreamerV3, SAC and PPO (stable-baselines3), 3 seeds each (9 runs), on the
# default track and env, each for the same number of env steps (trainer.steps: the budget, not
# the wall clock, is what is equal; DreamerV3 updates far more per env step).
# One run after another with Hydra's basic launcher: `f1exp-train sweeps=learners`;
# runs land in runs/train/multirun/<date>/<n>_agent=...,seed=... (conf/hydra/default.yaml).
trainer:
  steps: 100000
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      agent: dreamer,sac,ppo
      seed: 0,1,2
