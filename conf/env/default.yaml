# RaceEnv: sensor, action limits, episode rules. Rewards are their own group (conf/reward/).
lidar:
  beams: 1080          # Hokuyo UST-10LX class, as f1tenth_gym
  fov: 4.7             # rad
  max_range: 30.0      # m
  min_range: 0.0       # m
  noise_std: 0.01      # m, Gaussian
  offset: 0.275        # m ahead of base_link (f1tenth_gym_ros sim.yaml)
  downsample: 10       # min-pool groups: 1080 -> 108 observed beams
action:
  steer_max: ${vehicle.s_max}   # rad, a0 = +-1
  v_min: 0.5                    # m/s at a1 = -1
  v_max: 5.0                    # m/s at a1 = +1
speed_scale: 5.0       # m/s: observation speed = speed / speed_scale
start:
  mode: fixed          # fixed: at start.s; random: uniform s along the track every reset
  s: 0.0               # m along the centerline
  lateral: 0.0         # m, > 0 = left of the centerline
  speed: 0.0           # m/s at reset
# Rebuild the track every episode from its config with seed = the episode's seed (track=random:
# a new random track each time; a track without a seed is rebuilt the same).
new_track_each_episode: false
terminate_on_collision: true
time_limit: 60.0       # s of simulated time before truncation, or auto: max_laps x the track's
                       # length / min_mean_speed (each track its own; needs max_laps)
min_mean_speed: 1.0    # m/s: the slowest mean pace time_limit=auto waits for
max_laps: null         # truncate after this many completed laps (null: never)
wrong_way:
  distance: 2.0        # m driven backwards (from the best progress) that counts as wrong way
  terminate: true
