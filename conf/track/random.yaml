# A seeded random closed track (f1exp.tracks.random_track): a random periodic curvature profile,
# closed by a first-harmonic heading correction; deterministic for a given seed.
# The project's default training track: seed 31 is an 80 m clockwise loop with two S-bends:
# left turns of 67 and 72 degrees between right turns of 250 and 248, tightest radius 4.3 m.
defaults:
  - geometry@_here_: default   # walls and projection: conf/track/geometry/
  - _self_

_target_: f1exp.tracks.random_track
seed: 31
length: 80.0  # m, centerline length (met to a few mm)
width: 2.2  # m, full road width
min_radius: 3.0  # m, smallest radius of curvature of the centerline
min_gap: 1.0  # m, least wall-to-wall gap between parts of the road that are not neighbours
min_turn: 0.8  # rad, both a left and a right stretch must each turn at least this much
harmonics: 4  # highest harmonic of the curvature profile (features of length / harmonics)
curvature_spread: 1.0  # random curvature excursion, fraction of 1/min_radius - 2 pi/length
samples: 4096  # samples of the curvature profile per lap before resampling to `spacing`
max_tries: 100  # sub-seeds tried before giving up with a TrackError
mirror_probability: 0.5  # chance that a shape is mirrored, so it runs clockwise
