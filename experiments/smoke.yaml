# @package _global_
# A tiny end-to-end run: every part of the trainer once, in about a minute on 2 cores.
# f1exp-train experiments=smoke: prefill, updates, evaluation, checkpoint, TensorBoard.
# The agent's own small settings: experiments/agents/smoke_<agent>.yaml (conf/config.yaml).
defaults:
  - override /track: oval
  - override /sim: single_track
  - override /model: size1m

track:
  straight_length: 10.0
trainer:
  steps: 400
  num_envs: 2
  train_ratio: 64
  train_after: 100
  prefill_steps: 200
  log_every: 100
  eval_every: 200
  checkpoint_every: 200
  eval:
    episodes: 1
    laps: 1
env:
  time_limit: 8.0
eval:
  time_limit: 8.0
