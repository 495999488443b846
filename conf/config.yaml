# The one config every entry point composes (f1exp-train, f1exp-eval, f1exp-drive, make_env).
# Groups: one folder each under conf/; experiments/ and sweeps/ at the repository root join the
# search path (F1EXP_ROOT is set by the entry points before Hydra starts).
defaults:
  - _self_
  - track: random
  - sim: mujoco
  - vehicle: f1tenth
  - randomize: none
  - env: default
  - race: default
  - reward: progress
  - agent: dreamer
  - model: cpu
  - encoder: mlp
  - trainer: default
  - prefill: ftg
  - eval: default
  - logger: tensorboard
  - optional ros: default
  - hydra: default
  - experiments: null
  # a preset's settings for one agent (experiments/agents/PRESET_AGENT.yaml, e.g. smoke_sac):
  # what only that learner has (its buffer, its batch) sized for the preset
  - optional experiments/agents: ${experiments}_${agent}
  - sweeps: null

seed: 0
# auto = CUDA when present, else CPU
device: auto
# checkpoint to evaluate or drive with (a learned agent: agent=dreamer | sac | ppo | td3)
checkpoint: null
# a run directory to continue training from (f1exp-train resume=RUN_DIR)
resume: null
# a checkpoint whose weights start a new run (fine-tuning): its own run folder and record, a
# fresh replay and optimiser unless the two keys below say otherwise (f1exp-train
# init_from=RUN/best.pt)
init_from: null
# true: init_from's optimiser state too (moments and update count: a full checkpoint.pt, not an
# agent.pt of weights alone), so the learning rate goes on where that run's was, without warm-up
init_optimizer: false
# true: init_from's replay too (a full checkpoint.pt), the new run's steps added to it; the
# updates then start at once (trainer.train_after counts the replay's steps)
init_replay: false

hydra:
  searchpath:
    - file://${oc.env:F1EXP_ROOT,.}
