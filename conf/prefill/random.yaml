# Smoothed uniform random actions (f1exp/training/prefill.py RandomPolicy).
_target_: f1exp.training.prefill.RandomPolicy
_partial_: true          # the trainer adds the PolicyContext
smoothing: 0.8           # weight of the previous action
