# @package _global_
# sweeps=encoders with a fifth of the default env steps (trainer.steps 100000 -> 20000), sized for
# the 2-core machine: about 10-15 min per MLP run there, more for the CNNs (see
# experiments/bench_encoders.py for the update cost of each encoder).
defaults:
  - encoders

trainer:
  steps: 20000
  eval_every: 5000
  checkpoint_every: 5000
