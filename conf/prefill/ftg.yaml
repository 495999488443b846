# Follow-the-gap with Gaussian action noise fills the replay before the agent acts
# (f1exp/training/prefill.py NoisyPolicy, for trainer.prefill_steps env steps).
defaults:
  - /agent@base: ftg     # the driver under the noise: conf/agent/ftg.yaml
  - _self_

_target_: f1exp.training.prefill.NoisyPolicy
_partial_: true          # the trainer adds the PolicyContext
noise: 0.3               # std of the noise on FTG's normalised actions
