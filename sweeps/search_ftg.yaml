# @package _global_
# Optuna (TPE) tuning of follow-the-gap for lap time, through f1exp-eval.
# `f1exp-eval sweeps=search_ftg [track=...] [sim=...]`. Each trial drives eval.laps laps; a
# trial without a lap scores eval.time_limit (eval.objective=lap_time), so a crash is never the
# best. The sweep folder gets optimization_results.yaml and report.md / runs.csv (every trial).
defaults:
  - override /agent: ftg
  - override /hydra/sweeper: optuna
  - override /hydra/sweeper/sampler: tpe

eval:
  objective: lap_time
  render_png: false

hydra:
  mode: MULTIRUN
  sweep:
    subdir: trial_${hydra.job.num}   # the parameters are in each trial's run.json and runs.csv
  sweeper:
    direction: minimize
    study_name: ftg_search
    storage: null
    n_trials: 16
    n_jobs: 1
    max_failure_rate: 1.0
    sampler:
      seed: 0
      n_startup_trials: 6
    params:
      agent.policy.speed_max: interval(3.0, 7.0)
      agent.policy.speed_min: interval(1.0, 3.0)
      agent.policy.steer_gain: interval(0.8, 1.6)
      agent.policy.corner_slowdown: interval(0.4, 1.0)
      agent.policy.brake_distance: interval(3.0, 9.0)
