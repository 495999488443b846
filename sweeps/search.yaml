# @package _global_
# Optuna (TPE) search over learning rate, train ratio and imagination horizon.
# Hydra's Optuna sweeper maximises the final evaluation's mean progress (trainer.objective):
# `f1exp-train sweeps=search [experiments=...] [hydra.sweeper.n_trials=N]`;
# with `hydra/launcher=joblib` and `hydra.sweeper.n_jobs=2` two trials run side by side. A trial
# that fails is marked FAIL in the study and the search goes on (max_failure_rate: 1.0). The
# sweep folder gets optimization_results.yaml (best parameters) and report.md / runs.csv (every
# trial, its parameters, status and objective).
defaults:
  - override /hydra/sweeper: optuna
  - override /hydra/sweeper/sampler: tpe

trainer:
  objective: progress

hydra:
  mode: MULTIRUN
  sweep:
    subdir: trial_${hydra.job.num}   # the parameters are in each trial's run.json and runs.csv
  sweeper:
    direction: maximize     # progress; minimize for trainer.objective=lap_time
    study_name: dreamer_search
    storage: null           # in memory; the trials are in the sweep folder's runs.csv
    n_trials: 12
    n_jobs: 1               # trials asked for at a time (run side by side by the launcher)
    max_failure_rate: 1.0   # failed trials never end the study
    sampler:
      seed: 0
      n_startup_trials: 4   # random trials before TPE models the objective
    params:
      agent.opt.lr: tag(log, interval(3e-5, 3e-4))
      trainer.train_ratio: choice(32, 64, 128)
      agent.imag_length: choice(10, 15, 20)
