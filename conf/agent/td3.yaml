# Twin Delayed DDPG from stable-baselines3 (f1exp/learners/sb3_off_policy.py, as agent=sac).
# Settings: rl-baselines3-zoo hyperparams/td3.yml, BipedalWalker-v2 (Box2D continuous control;
# the zoo's td3.yml as read for this file, from before the v3 env): gamma 0.99, buffer_size 1e6,
# normal action noise std 0.1, learning_starts 10000, batch_size 100, learning_rate 1e-3,
# train_freq 1000 x gradient_steps 1000 (one gradient step per env step), net_arch [400, 300].
# Adjusted:
# - buffer_size 300000 (as agent=sac): SB3's Dict replay keeps both observations of each
#   transition in float32, and a run's checkpoint holds the buffer
# - learning_starts is trainer.prefill_steps + trainer.train_after (see conf/agent/sac.yaml)
name: td3
learner:                # what f1exp-train trains: the learner protocol (f1exp/learners/protocol.py)
  _target_: f1exp.learners.sb3_off_policy.OffPolicyLearner
  _partial_: true
policy:                 # what f1exp-eval and f1exp-drive drive with: the checkpoint's actor
  _target_: f1exp.learners.sb3_policy.SB3Policy.from_checkpoint
  _partial_: true
  path: ${checkpoint}
updates_per_env_step: 1.0   # gradient steps per env step over all envs (zoo: 1000 every 1000)
algorithm:              # the SB3 class and its constructor's keywords (the learner adds env, seed, device)
  _target_: stable_baselines3.TD3
  _partial_: true
  policy: MultiInputPolicy  # the Dict observation: each key flattened, concatenated
  learning_rate: 1.0e-3
  buffer_size: 300000
  batch_size: 100
  gamma: 0.99
  learning_starts: 0
  action_noise:         # exploration: added to each env's action (steering, speed), then clipped
    _target_: stable_baselines3.common.noise.NormalActionNoise
    mean: [0.0, 0.0]
    sigma: [0.1, 0.1]
  policy_kwargs:
    net_arch: [400, 300]
