# @package _global_
# Encoder comparison (issue "LiDAR as an image"): the same agent with the MLP over the scan, a CNN
# over the polar range image and a CNN over the bird's-eye grid, three seeds each (9 runs, one
# after another with Hydra's basic launcher). `f1exp-train sweeps=encoders [other overrides]`;
# runs land in runs/train/multirun/<date>/<n>_encoder=...,seed=... (conf/hydra/default.yaml).
# Add conv1d to the list to include the 1-D CNN over beams.
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      encoder: mlp,cnn_polar,cnn_bev
      seed: 0,1,2
