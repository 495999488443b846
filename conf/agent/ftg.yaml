# Follow-the-gap baseline (f1exp/agents/ftg.py). Angles in rad, distances in m, speeds in m/s.
name: ftg
policy:                    # the driver f1exp-eval and f1exp-drive build (with a PolicyContext)
  _target_: f1exp.agents.ftg.FollowTheGap
  _partial_: true
  field_of_view: 3.3       # only beams within +-1.65 rad of the heading are candidates
  bubble_radius: 0.45      # m kept clear around the closest obstacle (car half-width + margin)
  disparity_threshold: 0.5 # m: neighbouring beams differing by more are an obstacle edge
  gap_threshold: 1.5       # m: a beam farther than this is free
  aim_window: 1.0          # m: aim at the mean angle of beams within this of the deepest one
  steer_gain: 1.2          # steering = gain x target angle (then clipped to the limit)
  speed_max: 4.0
  speed_min: 1.5
  corner_slowdown: 0.8     # fraction of speed_max - speed_min lost at full lock
  brake_distance: 6.0      # m ahead below which speed falls linearly
