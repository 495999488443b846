# A seeded random closed track (f1exp.tracks.random_track): a random periodic curvature profile,
# closed by a first-harmonic heading correction; deterministic for a given seed.
# The project's default training track: seed 31 is an 80 m clockwise loop with two S-bends:
# left turns of 67 and 72 degrees between right turns of 250 and 248, tightest radius 4.3 m.
_target_: f1exp.tracks.random_track
seed: 31
# When true, the env builds a new track every episode by instantiating this config again with
# seed = the episode's seed; the generator itself only records the flag on the Track.
new_each_episode: false
length: 80.0  # m, centerline length (met to a few mm)
width: 2.2  # m, full road width
min_radius: 3.0  # m, smallest radius of curvature of the centerline
min_gap: 1.0  # m, least wall-to-wall gap between parts of the road that are not neighbours
min_turn: 0.8  # rad, both a left and a right stretch must each turn at least this much
harmonics: 4  # highest harmonic of the curvature profile (features of length / harmonics)
curvature_spread: 1.0  # random curvature excursion, fraction of 1/min_radius - 2 pi/length
samples: 4096  # samples of the curvature profile per lap before resampling to `spacing`
spacing: 0.25  # m between centerline vertices
max_tries: 100  # sub-seeds tried before giving up with a TrackError
mirror_probability: 0.5  # chance that a shape is mirrored, so it runs clockwise
width_tolerance: 0.05  # allowed fractional shortfall of a wall's distance at trimmed corners
# where another part of the track is h metres away along the normal (a hairpin's legs), each
# side of the road takes at most gap_share * h: a divider of (1 - 2 gap_share) h stays between
gap_share: 0.4
min_half_width: 0.3  # m, narrowest a side may become that way (the car is 0.31 m wide)
project_window: 3.0  # m of arc each side of a hint that project(xy, hint=s) searches
