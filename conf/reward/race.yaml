# Head-to-head racing (experiments=head_to_head): reward=distance_lap_crash (metres along the
# track, a wall crash priced at half a lap) plus the race's terms (f1exp.envs.rewards, paid by
# the multi-car env; in a one-car env they are zero): metres gained on the car directly ahead,
# a bonus per overtake (given back per overtake suffered), and causing contact priced in laps.
defaults:
  - distance_lap_crash
  - _self_
terms:
  gap:
    _target_: f1exp.envs.rewards.GapReward
    weight: 0.625              # per metre gained on the car ahead: half the distance term's 1.25
  overtake:
    _target_: f1exp.envs.rewards.OvertakeBonus
    weight: 1.0
    bonus: 12.5                # per pass (race.overtake_margin): 10 m of the distance term
  contact:
    _target_: f1exp.envs.rewards.ContactPenalty
    weight: 1.0
    lap_share: 0.25            # of a lap's distance reward, per step in contact at fault
    per_metre: ${..progress.weight}   # the distance term's weight: both in the same unit
