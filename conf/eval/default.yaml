# Evaluation episodes (f1exp-eval, and periodic evaluation during training).
episodes: 3
laps: 2                  # an episode ends after this many laps, a collision, or the time limit
time_limit: 600.0        # s: two laps of the longest real circuit (550 m) at about 2 m/s
start:                   # on the centerline at s = 0 facing along it
  mode: fixed
  s: 0.0
  lateral: 0.0
num_envs: 1              # > 1: episodes run side by side in this many envs (episode k < num_envs
                         # starts with seed + k as in the sequential run; later ones continue
                         # each env's random stream)
workers: none            # none: those envs in this process; process: one worker process each
render_png: true         # top-down trajectory picture per episode
objective: progress      # what f1exp-eval returns to a sweeper: progress | lap_time (trainer.objective)
