# @package _global_
# Encoder comparison: MLP, polar-image CNN and bird's-eye CNN, 3 seeds each (9 runs).
# The same agent with each encoder (issue "LiDAR as an image"), one run after another with
# Hydra's basic launcher: `f1exp-train sweeps=encoders [other overrides]`;
# runs land in runs/train/multirun/<date>/<n>_encoder=...,seed=... (conf/hydra/default.yaml).
# Add conv1d to the list to include the 1-D CNN over beams.
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      encoder: mlp,cnn_polar,cnn_bev
      seed: 0,1,2
