# Domain randomisation for the generalist (f1exp/sim/randomize.py): drawn uniformly per episode
# from the env's seeded generator, reported in info["domain"] and logged as domain/* per episode.
# Scales multiply the nominal value of conf/vehicle; [low, high].
_target_: f1exp.sim.randomize.DomainRandomizer
ranges:
  friction_scale: [0.75, 1.1]     # x mu 1.0489: worn tyres or a dusty floor to fresh rubber
  mass_scale: [0.9, 1.2]          # x m 3.74 kg: a battery and sensors more or less
  accel_scale: [0.7, 1.1]         # x a_max 9.51 m/s^2: motor and battery state
  top_speed: [7.5, 9.5]           # m/s: the motor's top speed around the 8 m/s command range
  steer_max_scale: [0.85, 1.05]   # x s_max 0.4189 rad: linkage play and servo travel
  steer_rate_scale: [0.7, 1.2]    # x sv_max 3.2 rad/s: servo speed
  lidar_noise_std: [0.0, 0.05]    # m: range noise (env.lidar.noise_std is 0.01)
  lidar_dropout: [0.0, 0.05]      # chance a beam returns nothing
  latency_steps: [0, 2]           # control steps of 40 ms between an action and the car
