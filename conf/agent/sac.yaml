# Soft Actor-Critic from stable-baselines3 (f1exp/learners/sb3_off_policy.py): SB3's networks,
# losses and replay buffer, f1exp's loop, vector env, evaluation and checkpoints.
# Settings: rl-baselines3-zoo hyperparams/sac.yml, BipedalWalker-v3 (Box2D continuous control,
# like this task a 2-D action from a 1-D range scan): learning_rate 7.3e-4, buffer_size 300000,
# batch_size 256, ent_coef auto, gamma 0.98, tau 0.02, train_freq 64 x gradient_steps 64 (one
# gradient step per env step), learning_starts 10000, net_arch [400, 300]. Adjusted:
# - use_sde (gSDE) off: SB3 resamples its noise inside learn(), which f1exp's loop replaces;
#   plain Gaussian exploration instead (log_std_init belongs to gSDE, dropped with it)
# - learning_starts is trainer.prefill_steps (the prefill policy drives) + trainer.train_after
#   (transitions stored before the first gradient step), so SB3's own is 0
name: sac
learner:                # what f1exp-train trains: the learner protocol (f1exp/learners/protocol.py)
  _target_: f1exp.learners.sb3_off_policy.OffPolicyLearner
  _partial_: true
policy:                 # what f1exp-eval and f1exp-drive drive with: the checkpoint's actor
  _target_: f1exp.learners.sb3_policy.SB3Policy.from_checkpoint
  _partial_: true
  path: ${checkpoint}
updates_per_env_step: 1.0   # gradient steps per env step over all envs (zoo: 64 every 64 steps)
algorithm:              # the SB3 class and its constructor's keywords (the learner adds env, seed, device)
  _target_: stable_baselines3.SAC
  _partial_: true
  policy: MultiInputPolicy  # the Dict observation: each key flattened, concatenated
  learning_rate: 7.3e-4
  buffer_size: 300000   # transitions (one observation dict and its successor each, float32)
  batch_size: 256
  ent_coef: auto
  gamma: 0.98
  tau: 0.02
  learning_starts: 0
  policy_kwargs:
    net_arch: [400, 300]
