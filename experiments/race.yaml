# @package _global_
# f1exp-race's preset (the entry point adds experiments=race): drivers racing each other on real
# circuits -> races.md, races.csv, results.json and a picture of every race.
defaults:
  - override /track: circuit
  - override /sim: single_track

race:
  drivers:
    - {agent: ftg}
    - {agent: pure_pursuit, speed_scale: 0.85}
  circuits: [Spielberg, Monza, Oschersleben]
  seeds: 2                 # race j of a circuit with seed + j
  laps: 2
  grid:
    order: rotate          # over 2 seeds each of 2 drivers starts once from pole
track:
  name: each               # set to each circuit of race.circuits in turn
env:
  action:
    v_max: 8.0             # m/s: the raceline's top speed, the leaderboard's speed envelope
