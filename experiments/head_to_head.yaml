# @package _global_
# Head to head (f1exp-train experiments=head_to_head): the shipped generalist fine-tuned to race
# one opponent on a two-car grid, starting from the back, on a new generated circuit every
# episode. The opponent is drawn per episode from a pool of speeds and kinds: pure pursuit at
# 0.8 to 0.95 of its speed profile (a generated circuit has no raceline: pure pursuit follows
# its centerline's, conf/agent/pure_pursuit.yaml) and follow-the-gap. reward=race pays the
# distance, the metres gained on the car ahead and each overtake, and prices a crash and
# causing contact in laps. Same contract and fine-tuning schedule as experiments=specialist.
defaults:
  - override /track: generator
  - override /sim: single_track
  - override /reward: race
  - override /model: cpu

init_from: ${f1exp_repo:}/experiments/results/generalist/agent.pt
env:
  new_track_each_episode: true
  action:
    v_max: 8.0           # m/s at a1 = +1: the generalist's envelope (its weights assume it)
  speed_scale: 8.0       # m/s: observation speed = speed / speed_scale
  time_limit: 60.0       # s per training episode, as the generalist's
race:
  learner_start: back    # behind the opponent: it has to pass to lead
  # contact: end (conf/race/default.yaml): causing contact ends the episode, as f1exp-race's races
  opponents:
    - - {agent: pure_pursuit, speed_scale: 0.8}
      - {agent: pure_pursuit, speed_scale: 0.875}
      - {agent: pure_pursuit, speed_scale: 0.95}
      - {agent: ftg}
trainer:
  steps: 150000
  prefill_steps: 0       # the generalist drives from the first step: no slow prefill laps
  train_after: 20000     # updates wait for 20 k steps of its own driving (experiments=specialist)
  eval_every: 5000
  checkpoint_every: 5000
  eval:
    # held-out circuits (training draws seeds below 2**31), against the same pool
    tracks: [generator@2147483648, generator@2147483649, generator@2147483650]
    episodes: 2
    laps: 2
agent:
  opt:
    lr: 4.0e-5           # the reference's rate: fine-tuning moves trained weights, gently
    warmup: 1000         # updates (the reference's warm-up)
  policy:
    latent: mode         # evaluation drives on the latent's mode (README, specialist)
eval:
  time_limit: auto       # laps x the track's length / min_mean_speed
  min_mean_speed: 4.0    # m/s: the generalist's pace with margin
