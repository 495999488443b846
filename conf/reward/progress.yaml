# racecar_gym-style progress: 100 x lap fraction gained each step (wrap-safe), a collision
# penalty, and a small action-rate penalty that discourages steering chatter.
terms:
  progress:
    _target_: f1exp.envs.rewards.ProgressReward
    weight: 100.0
  collision:
    _target_: f1exp.envs.rewards.CollisionPenalty
    weight: 1.0
    penalty: 10.0
  action_rate:
    _target_: f1exp.envs.rewards.ActionRatePenalty
    weight: 0.01
