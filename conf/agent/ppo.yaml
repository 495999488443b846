# Proximal Policy Optimisation from stable-baselines3 (f1exp/learners/sb3_ppo.py): SB3's
# networks, losses and rollout buffer, f1exp's loop, vector env, evaluation and checkpoints.
# Settings: rl-baselines3-zoo hyperparams/ppo.yml, BipedalWalker-v3 (Box2D continuous control,
# like this task a 2-D action from a 1-D range scan): n_steps 2048, batch_size 64, gae_lambda
# 0.95, gamma 0.999, n_epochs 10, ent_coef 0.0, learning_rate 3e-4, clip_range 0.18. Adjusted:
# - the zoo's normalize (VecNormalize) is not used: f1exp's observations are already scaled to
#   about [0, 1] by the observation contract, and evaluation must see the env's own
# - n_envs is trainer.num_envs (the zoo: 32), so a rollout is n_steps x trainer.num_envs rows
# PPO learns from its own actions only: the trainer skips trainer.prefill_steps for it.
name: ppo
learner:                # what f1exp-train trains: the learner protocol (f1exp/learners/protocol.py)
  _target_: f1exp.learners.sb3_ppo.PPOLearner
  _partial_: true
policy:                 # what f1exp-eval and f1exp-drive drive with: the checkpoint's actor
  _target_: f1exp.learners.sb3_policy.SB3Policy.from_checkpoint
  _partial_: true
  path: ${checkpoint}
algorithm:              # the SB3 class and its constructor's keywords (the learner adds env, seed, device)
  _target_: stable_baselines3.PPO
  _partial_: true
  policy: MultiInputPolicy  # the Dict observation: each key flattened, concatenated
  n_steps: 2048         # rows per env per rollout
  batch_size: 64
  gae_lambda: 0.95
  gamma: 0.999
  n_epochs: 10
  ent_coef: 0.0
  learning_rate: 3.0e-4
  clip_range: 0.18
