# CNN over a bird's-eye occupancy grid of the LiDAR scan (f1exp/dreamer/lidar_encoders.py
# BirdsEyeCNNEncoder). The env and the replay keep the 1-D scan; the encoder rasterises it in
# torch, without gradients (f1exp/dreamer/lidar_images.py BirdsEyeGrid): x forward, y left of the
# origin; row 0 = x_max, column 0 = y_max (seen from above, car pointing up). Each beam's hit point
# lands in its pixel (`hit`); with ray_fill, pixels whose centres lie before the hit in their
# beam's angular sector are `free`; everything else is `unknown`. Hits outside the grid are dropped.
# Tokens = flattened CNN features ++ MLP(symlog(speed, steering, prev_action)) of model.enc_units.
defaults:
  - decoder: scan       # scan (recommended: what encoder=mlp does, so the encoders differ only in
                        # what they see) | image (a transposed-conv decoder of this raster)
  - _self_

_target_: f1exp.dreamer.lidar_encoders.BirdsEyeCNNEncoder
_partial_: true         # the world model adds obs_space, units (model.enc_units), norm, act, eps
lidar_key: lidar
lidar: ${env.lidar}     # beam geometry: beams, fov, downsample, max_range, offset
image:
  rows: 64              # pixels along x
  cols: 64              # pixels along y
  x_min: -4.0           # m: the grid covers x in [x_min, x_max] ...
  x_max: 12.0
  y_min: -8.0           # m: ... and y in [y_min, y_max]: 0.25 m pixels by default
  y_max: 8.0
  origin: sensor        # sensor | base_link (the LiDAR sits env.lidar.offset ahead of it)
  ray_fill: true        # mark the free space between the sensor and each hit
  unknown: 0.5
  free: 0.0
  hit: 1.0
cnn:                    # DreamerV3 CNN: per stage conv(stride) -> RMSNorm over channels -> SiLU
  depth: ${model.cnn_depth}   # scales with the size preset (conf/model/*.yaml)
  mults: [2, 4, 8, 16]  # channels = depth x mult, doubling per stage (DreamerV3 paper)
  kernel: 4
  stride: 2             # 64 x 64 -> 32 -> 16 -> 8 -> 4
vector:                 # the other 1-D keys, as encoder=mlp treats them
  layers: 3
  symlog: true
  keys: null            # null = every 1-D observation key except lidar_key
