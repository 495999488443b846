# A track from a centerline CSV (f1tenth_racetracks / TUMFTM racetrack-database format:
# `# x_m, y_m, w_tr_right_m, w_tr_left_m`, loop closed implicitly), e.g.
#   track=csv track.path=/work/shared/tracks/f1tenth_racetracks/Spielberg_centerline.csv
# A relative path is taken from the directory Hydra was started in.
_target_: f1exp.tracks.load_csv
path: ???
scale: 1.0  # multiplies coordinates and widths (0.1: a full-size TUMFTM circuit at F1TENTH scale)
spacing: 0.25  # m between resampled centerline vertices
smoothing: 0.4  # m, standard deviation of the periodic Gaussian smoothing along the track
min_points: 10  # fewest data rows accepted
width_tolerance: 0.05  # allowed fractional shortfall of a wall's distance at trimmed corners
# where another part of the track is h metres away along the normal (a hairpin's legs), each
# side of the road takes at most gap_share * h: a divider of (1 - 2 gap_share) h stays between
gap_share: 0.4
min_half_width: 0.3  # m, narrowest a side may become that way (the car is 0.31 m wide)
project_window: 3.0  # m of arc each side of a hint that project(xy, hint=s) searches
