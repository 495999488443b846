# Evaluation episodes (f1exp-eval, and periodic evaluation during training).
episodes: 3
laps: 2                  # an episode ends after this many laps, a collision, or the time limit
# s, or auto: laps x the track's length / min_mean_speed, so that the laps asked for fit on any
# track (Spa, the longest real circuit at 551 m: 1102 s for 2 laps; the default random track's
# 80 m lap: 80 s, more than a 60 s training episode). An episode the limit cuts short of its
# laps is a warning and counted (summary time_limited).
time_limit: auto
min_mean_speed: 1.0      # m/s: twice the slowest command (env.action.v_min): a driver slower than
                         # this over the laps asked for is crawling, not worth waiting for
start:                   # on the centerline at s = 0 facing along it
  mode: fixed
  s: 0.0
  lateral: 0.0
num_envs: 1              # > 1: episodes run side by side in this many envs (episode k runs
                         # with seed + k, env and policy, as in the sequential run)
workers: none            # none: those envs in this process; process: one worker process each
render_png: true         # top-down trajectory picture per episode
objective: progress      # what f1exp-eval returns to a sweeper: progress | lap_time (trainer.objective)
