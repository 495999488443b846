# Head-to-head races: the multi-car env (f1exp.make_parallel_env, f1exp/envs/multi_car.py).
# make_env's RaceEnv always drives one car and reads none of this.
cars: 2                # cars on the track, car_0 on pole
# What a car-car contact does to the car at fault (the one whose velocity points into the
# other: the rear car of a rear-end hit, both head on): end (its race ends, terminated),
# penalty (contact_penalty off its reward for every step in contact; not beside reward=race's
# contact term, which prices it too: refused), none (reported only).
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
  # f1exp-race: which driver starts where (f1exp/evaluation/races.py): listed (race.drivers'
  # order, the first on pole) | rotate (race j of a circuit shifts it by j) | drawn (from the seed)
  order: listed

# One race (f1exp-race, f1exp/evaluation/races.py): race.cars becomes the number of drivers.
# Each driver is an agent=OPTION of conf/agent/ with, optionally, its policy's settings changed,
# a checkpoint, a factor on its speed commands and a name for the tables
# (f1exp/agents/drivers.py): {agent: pure_pursuit, speed_scale: 0.85, policy: {...}, name: pp}.
# A learned driver with a checkpoint ({agent: dreamer, checkpoint: PATH}) drives its car under
# the checkpoint's observation contract (speed scale, action envelope; the race's LiDAR geometry).
drivers: []
laps: 2                # the race's length; a car that finishes drives on until the race ends
grace: 10.0            # s after the leader's finish that the others may still finish
time_limit: auto       # s, or auto: laps x the track's length / min_mean_speed
min_mean_speed: 1.0    # m/s: the slowest race pace time_limit=auto waits for
# m of track one car must lead another by, having trailed it, for a pass to count: two cars side
# by side swap places along the centreline back and forth without passing
overtake_margin: 0.5
# Opponents in make_env's single-car env (f1exp/envs/opponents.py): when the list is non-empty the
# learner is car 0 of a multi-car env (race.cars = 1 + opponents) whose other cars these drive,
# each a driver node as above: [{agent: pure_pursuit, speed_scale: 0.9}], or a list of them (a
# pool: one drawn per episode drives that car): [[{agent: ftg}, {agent: pure_pursuit}]].
opponents: []
# The learner's grid slot against race.opponents: pole (car 0's) | back (behind them all, the
# opponents in their order ahead of it: it has to pass to lead).
learner_start: pole
# What builds the opponents' drivers from their nodes (a _target_: the env names no agent in code).
opponent_drivers:
  _target_: f1exp.agents.drivers.build_drivers
  _partial_: true
# What gives each opponent's car its env node: the config's, or a learned driver's checkpoint's
# observation contract (f1exp/agents/drivers.py: driver_envs).
opponent_envs:
  _target_: f1exp.agents.drivers.driver_envs
  _partial_: true
# f1exp-race (experiments/race.yaml): the circuits raced (null: the configured track; with
# track=circuit a list of names), the races per circuit (race j with seed + j), the folder.
circuits: null
seeds: 1
out: null              # null: the run directory
