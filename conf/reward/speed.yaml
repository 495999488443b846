# Speed along the centerline (m/s x dt: metres gained) with a centerline-offset penalty.
terms:
  speed:
    _target_: f1exp.envs.rewards.TrackSpeedReward
    weight: 1.0
  centerline:
    _target_: f1exp.envs.rewards.CenterlinePenalty
    weight: 0.05
  collision:
    _target_: f1exp.envs.rewards.CollisionPenalty
    weight: 1.0
    penalty: 10.0
