# Settings every track shares: how its walls are built from the centerline and widths, and how
# the car's position is projected onto it (f1exp/tracks/track.py).
spacing: 0.25  # m between centerline vertices
width_tolerance: 0.05  # allowed fractional shortfall of a wall's distance at trimmed corners
# where another part of the track is h metres away along the normal (a hairpin's legs), each
# side of the road takes at most gap_share * h: a divider of (1 - 2 gap_share) h stays between
gap_share: 0.4
min_half_width: 0.3  # m, narrowest a side may become that way (the car is 0.31 m wide)
project_window: 3.0  # m of arc each side of a hint that project(xy, hint=s) searches
