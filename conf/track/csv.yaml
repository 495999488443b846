# A track from a centerline CSV (f1tenth_racetracks / TUMFTM racetrack-database format:
# `# x_m, y_m, w_tr_right_m, w_tr_left_m`, loop closed implicitly), e.g.
#   track=csv track.path=/work/shared/tracks/f1tenth_racetracks/Spielberg_centerline.csv
# A relative path is taken from the directory Hydra was started in.
defaults:
  - geometry@_here_: default   # walls and projection: conf/track/geometry/
  - _self_

_target_: f1exp.tracks.load_csv
path: ???
scale: 1.0  # multiplies coordinates and widths (0.1: a full-size TUMFTM circuit at F1TENTH scale)
smoothing: 1.0  # m, standard deviation of the periodic Gaussian smoothing along the track:
# at 1.0 m every raceline of f1tenth_racetracks keeps >= 0.23 m from both walls (TUMFTM optimised
# them on a spline-smoothed reference line); at 0.4 m the YasMarina hairpin's inner wall touches it
raceline: true  # load <Name>_raceline.csv beside <Name>_centerline.csv if there (track.raceline)
min_points: 10  # fewest data rows accepted
max_vertices: 200000  # most resampled vertices (50 km at 0.25 m): more means track.scale is off
