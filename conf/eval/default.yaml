# Evaluation episodes (f1exp-eval, and periodic evaluation during training).
episodes: 3
laps: 2                  # an episode ends after this many laps, a collision, or the time limit
time_limit: 600.0        # s: two laps of the longest real circuit (550 m) at about 2 m/s
start:                   # on the centerline at s = 0 facing along it
  mode: fixed
  s: 0.0
  lateral: 0.0
render_png: true         # top-down trajectory picture per episode
