# Progress paid per metre along the centerline instead of per lap (f1exp.envs.rewards.
# DistanceReward): the same reward per second at the same speed on any track length. The weight
# 1.25 = 100 / 80 m keeps the default track's scale (reward=progress pays 100 per 80 m lap), so
# the collision and action-rate terms keep their meaning; they come from reward=progress.
defaults:
  - progress
  - _self_
terms:
  progress:
    _target_: f1exp.envs.rewards.DistanceReward
    weight: 1.25   # per metre gained
