# @package _global_
# A tiny end-to-end run: every part of the trainer once, in about a minute on 2 cores.
# f1exp-train experiments=smoke: prefill, updates, evaluation, checkpoint, TensorBoard.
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
agent:
  compile: false   # its ~300 updates would wait longer for the compiler than they take
  compute_dtype: float32  # what auto takes for these small eager updates, without its probe
                          # (seconds of a one-minute run; tests/dreamer/test_dtype_probe.py)
  replay:
    batch: 4
    length: 16
    capacity: 10000
  opt:
    warmup: 10
