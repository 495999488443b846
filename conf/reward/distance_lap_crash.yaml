# reward=distance with a crash priced in laps (f1exp.envs.rewards.LapCollisionPenalty): a
# collision costs the distance reward of `lap_share` of the track's lap instead of a fixed 10.
defaults:
  - distance
  - _self_
terms:
  collision: null              # a term set to null is off: replaced by `crash`
  crash:
    _target_: f1exp.envs.rewards.LapCollisionPenalty
    weight: 1.0
    lap_share: 0.5             # of a lap's distance reward
    per_metre: ${..progress.weight}   # the distance term's weight: both in the same unit
