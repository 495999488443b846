# @package _global_
# sweeps=encoders cut to 30 k env steps and 2 seeds (6 runs), for a 2-core machine.
# (The default MLP agent's first clean lap came at 30 k.) About 25-35 min per run there with
# two runs side by side (trainer.torch_threads=1 each); see the README's encoder table.
defaults:
  - encoders

hydra:
  sweeper:
    params:
      seed: 0,1

trainer:
  steps: 30000
  eval_every: 5000
  checkpoint_every: 10000
