# @package _global_
# The generalist (f1exp-train experiments=generalist): DreamerV3 trained on a new procedural
# circuit every episode (track=generator, whose ranges cover the 23 real circuits' features:
# experiments/results/track_features.txt), with the car, LiDAR and latency randomised per
# episode (randomize=generalist), progress paid per metre (reward=distance: the same scale on
# a 200 m and a 600 m lap), and the speed envelope opened to the racelines' 8 m/s. The real
# circuits are the test set: neither training nor model selection sees them; periodic
# evaluation (and best.pt) uses held-out generator seeds >= 2**31, which per-episode training
# seeds (drawn below 2**31) never reach.
defaults:
  - override /track: generator
  - override /sim: single_track   # 4.5x MuJoCo's env rate; both carry the randomisation
  - override /randomize: generalist
  - override /reward: distance
  - override /model: cpu

# Backend-specific tuning, per backend: each sim config reads only its own node (conf/sim/), so
# this preset composes with sim=mujoco as well
sim_tuning:
  single_track:
    # A car 20 % heavier with 10 % more grip makes RK4 at dt = 0.01 s unstable below 0.7 m/s
    # (sim.dt check): the kinematic model takes over below 0.8 m/s instead of 0.5
    kinematic_below: 0.8
env:
  new_track_each_episode: true
  action:
    v_max: 8.0           # m/s at a1 = +1: the racelines' top speed (REFERENCE.md)
  speed_scale: 8.0       # m/s: observation speed = speed / speed_scale
  time_limit: 60.0       # s per training episode: most of a lap of the longer circuits at 8 m/s
trainer:
  steps: 1000000
  eval_every: 10000
  checkpoint_every: 10000
  eval:
    # held-out circuits: seeds the training episodes never draw (they draw below 2**31)
    tracks: [generator@2147483648, generator@2147483649, generator@2147483650]
    episodes: 1
    laps: 1
eval:
  # auto: laps x the track's length / min_mean_speed: every lap asked for fits (a Monza lap takes
  # the generalist about 78.5 s, 111 s are allowed), and a stuck agent does not stall training
  time_limit: auto
  min_mean_speed: 4.0    # m/s: half the envelope's top speed (the generalist averages 5-6 m/s)

# How experiments/track_features.py and tests/tracks/test_circuit_generator.py measure tracks
# (f1exp/tracks/features.py), and the real circuits' envelope the generator must cover.
features:
  smoothing: 1.0            # m, Gaussian smoothing of the centerline before curvature
  straight_curvature: 0.02  # 1/m: a straight is a stretch with |curvature| below this (R > 50 m)
  samples: 200              # generator seeds measured
  first_seed: 0
  # a real circuit's feature counts as covered within this fraction of the spread of a test's
  # sample (24 seeds) beyond its extremes
  coverage_margin: 0.05
  # real circuits whose feature lies outside the generator's sample, and why it is accepted
  uncovered:
    min_radius: [IMS]       # an oval, tightest radius 14.6 m: every generated circuit is tighter
