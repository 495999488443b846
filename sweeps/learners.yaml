# @package _global_
# Learner comparison: DreamerV3, SAC and PPO (stable-baselines3), 3 seeds each (9 runs), on the
# default track and env, each given the same training wall-clock (trainer.minutes) on this
# machine, two jobs side by side (joblib: each job takes cores / n_jobs torch threads).
# f1exp-report compares them twice: at the end (equal minutes) and at the largest env step
# every run's evaluations reached (equal env steps; DreamerV3 updates far more per env step,
# so it reaches fewer). `f1exp-train sweeps=learners [trainer.minutes=M]`;
# runs land in runs/train/multirun/<date>/<n>_agent=...,seed=... (conf/hydra/default.yaml).
defaults:
  - override /hydra/launcher: joblib

trainer:
  minutes: 22
  steps: 10000000     # not the budget here: trainer.minutes ends each run
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      agent: dreamer,sac,ppo
      seed: 0,1,2
