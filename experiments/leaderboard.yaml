# @package _global_
# f1exp-leaderboard's preset (the entry point adds experiments=leaderboard): one driver on a set
# of real circuits -> a Markdown table, a CSV and one PNG of every trajectory, against each
# circuit's raceline lap time.
defaults:
  - override /track: circuit

leaderboard:
  circuits: all            # all (every circuit in track.folder) or a list: [Spielberg, Monza]
  workers: 1               # circuits evaluated side by side in this many worker processes
  out: null                # folder for leaderboard.md/.csv/.png (null: the run directory)
  grid_columns: 6          # pictures per row in trajectories.png
  # each circuit run this many times, run j with seed + j x eval.episodes: the table gives the
  # share of clean runs and the spread of lap times (a learned driver samples its latent, and
  # LiDAR noise differs per seed)
  seeds: 3
track:
  name: each               # set to each circuit of leaderboard.circuits in turn
env:
  action:
    v_max: 8.0             # m/s: the raceline's top speed, the speed envelope every driver gets
eval:
  episodes: 1              # per circuit and seed
  laps: 2                  # from a standing start: the second lap is a flying lap
  render_png: false        # one grid picture instead of one per episode
