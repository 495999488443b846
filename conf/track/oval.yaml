# An oval: two straights joined by semicircles, driven counter-clockwise; s = 0 is the middle of
# the bottom straight. straight_length 0 gives a circle.
defaults:
  - geometry@_here_: default   # walls and projection: conf/track/geometry/
  - _self_

_target_: f1exp.tracks.oval
straight_length: 20.0  # m, length of each straight
radius: 5.0  # m, centerline radius of the semicircles
width: 2.2  # m, full road width (the real F1TENTH circuits: 2.2 m)
