# @package _global_
# A specialist (f1exp-train experiments=specialist): the shipped generalist fine-tuned on one
# real circuit (track.name, Spielberg by default) from LiDAR alone: no map and no raceline in its
# observation. It starts from the generalist's weights (init_from) with a fresh replay, drives
# with the generalist's observation and action contract (8 m/s envelope, speed scale 8), and is
# selected on laps of the circuit it trains on (a specialist is judged where it races).
defaults:
  - override /track: circuit
  - override /sim: single_track
  - override /reward: distance_lap_crash   # a crash costs half a lap: speed is not worth it
  - override /model: cpu

init_from: ${f1exp_repo:}/experiments/results/generalist/agent.pt
track:
  name: Spielberg
env:
  action:
    v_max: 8.0           # m/s at a1 = +1: the generalist's envelope (its weights assume it)
  speed_scale: 8.0       # m/s: observation speed = speed / speed_scale
  time_limit: 60.0       # s per training episode: more than a lap at the generalist's pace
trainer:
  steps: 150000
  prefill_steps: 0       # the generalist drives from the first step: no slow prefill laps
  # The first update waits for 20 k steps of the generalist's own driving: on a replay of a
  # few laps the world model overfits within tens of updates and the actor, trained in its
  # imagination, forgets how to drive (tried: collapsed after ~60 updates at train_after 2000)
  train_after: 20000
  eval_every: 5000
  checkpoint_every: 5000
  eval:
    tracks: [train]
    episodes: 3          # seeds seed..seed+2: best.pt must be clean on each
    laps: 2              # from the standing start: the second is a flying lap, as the leaderboard
agent:
  opt:
    lr: 4.0e-5           # the reference's rate: fine-tuning moves trained weights, gently
    warmup: 1000         # updates (the reference's warm-up)
  policy:
    latent: mode         # evaluation drives on the latent's mode (measured: README, specialist)
eval:
  time_limit: auto       # laps x the track's length / min_mean_speed
  min_mean_speed: 4.0    # m/s: the generalist's pace with margin (about 5.6 m/s on Spielberg)
