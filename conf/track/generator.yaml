# Seeded random circuits shaped like the real ones (f1exp/tracks/circuit_generator.py): per seed
# a lap length, road width, hairpin radius and main-straight length drawn from these ranges,
# corners joined by short straights. The generalist trains on a new seed every episode
# (env.new_track_each_episode=true); its ranges cover the features of the 23 real circuits
# (experiments/results/track_features.txt: 260-554 m, 2.2 m wide, tightest radius 0.5-2.4 m
# and 14.6 m on the IMS oval, longest straight 33-107 m). Ranges are [low, high], uniform
# (radii log-uniform).
defaults:
  - geometry@_here_: default   # walls and projection: conf/track/geometry/
  - _self_

_target_: f1exp.tracks.random_circuit
seed: 0
length: [200.0, 600.0]        # m, lap length
width: [1.7, 2.6]             # m, full road width (one per circuit)
hairpin_radius: [0.4, 3.0]    # m, radius of the one tightest corner (the car turns on 0.74 m)
main_straight: [15.0, 110.0]  # m, the main straight (the longest one)
corner_radius: [1.5, 15.0]    # m, radius of the other corners
corner_angle: [0.3, 2.0]      # rad, how far each of them turns
hairpin_angle: [1.6, 2.8]     # rad, how far the hairpin turns
short_straight: [1.0, 20.0]   # m, straights between corners (scaled to fill the lap)
left_share: 0.7               # chance a corner turns left (the lap turns left overall)
min_radius: 0.35              # m, no radius of curvature below this (after closing the loop)
min_gap: 0.2                  # m, least centerline distance beyond the road width between ...
neighbour_arc: 12.0           # ... parts of the road more than this far apart along it, m
transition: 0.3               # m, smoothing of the curvature: corner entries ease in
sample_spacing: 0.1           # m between samples of the curvature profile
max_tries: 200                # sub-seeds tried before giving up with a TrackError
mirror_probability: 0.5       # chance that a circuit is mirrored, so it runs clockwise
