# Head-to-head races: the multi-car env (f1exp.make_parallel_env, f1exp/envs/multi_car.py).
# make_env's RaceEnv always drives one car and reads none of this.
cars: 2                # cars on the track, car_0 on pole
# What a car-car contact does to the car at fault (the one whose velocity points into the
# other: the rear car of a rear-end hit, both head on): end (its race ends, terminated),
# penalty (contact_penalty off its reward for every step in contact), none (reported only).
# Wall contacts follow env.terminate_on_collision and the reward's collision term, as for one car.
contact: end
contact_penalty: 1.0   # reward per step of contact at fault (contact=penalty)
fault_speed: 0.05      # m/s towards the other car above which a car is at fault (above creep)
# Staggered grid behind the start line (env.start.s; env.start.mode=random draws the line):
# slot k's base_link at behind + k * spacing metres back along the centerline, stagger metres
# to the left of it in even slots and to the right in odd ones.
grid:
  behind: 0.5          # m
  spacing: 1.5         # m, well over a car length (vehicle.length)
  stagger: 0.3         # m
