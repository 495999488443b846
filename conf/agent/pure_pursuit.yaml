# Pure pursuit along the track's raceline (f1exp/agents/pure_pursuit.py): the classical F1TENTH
# racing stack. It reads the car's pose: the env's info["pose"] in f1exp-eval, odometry
# (ros.topics.odom, map frame = the track files' frame) in f1exp-drive. Tuned once for all
# circuits (README, Results). The raceline tops out at 8 m/s: give it the speed envelope with
# env.action.v_max=8.0 (the leaderboard does), else its speeds are capped at env.action.v_max.
name: pure_pursuit
policy:
  _target_: f1exp.agents.pure_pursuit.PurePursuit
  _partial_: true
  track: ${track}          # the track it follows: the same config as the env's (or the car's map)
  reference: raceline      # raceline (the centerline where the track has none) | centerline
  lf: ${vehicle.lf}        # m: the wheelbase lf + lr of the bicycle geometry
  lr: ${vehicle.lr}
  lookahead_min: 0.8       # m: ld = clip(min + gain x speed, min, max)
  lookahead_gain: 0.1      # s
  lookahead_max: 2.5       # m
  speed_factor: 0.9        # x the raceline's speed profile
  speed_preview: 0.2       # s ahead of the nearest point where the target speed is read
  search_window: 4.0       # m of line each side of the last nearest point searched
  understeer_gradient: 0.004 # rad per m/s^2 of lateral acceleration beyond the kinematic angle
  latency: 0.0             # s: pursue from the pose predicted this far ahead (actuation lag)
  lookahead_offset_gain: 1.0  # m of lookahead added per m of distance from the line
  # Off the line (a start away from it) the target speed is at most rejoin_speed until the car
  # is within join_distance of the line and join_heading of its direction; again beyond
  # leave_distance: it joins the line at a shallow angle instead of overshooting into a wall.
  join_distance: 0.1       # m
  join_heading: 0.05       # rad
  leave_distance: 0.3      # m
  rejoin_speed: 3.0        # m/s
  centerline:              # speed from curvature on a centerline (tracks.Raceline.from_path)
    lateral_acceleration: 6.0   # m/s^2
    acceleration: 6.0           # m/s^2
    braking: 6.0                # m/s^2
    top_speed: 8.0              # m/s
