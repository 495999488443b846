# CNN over a polar range image of the LiDAR scan (f1exp/dreamer/lidar_encoders.py PolarCNNEncoder).
# The env and the replay keep the 1-D scan; the encoder rasterises it in torch, without gradients
# (f1exp/dreamer/lidar_images.py PolarImage): pixel (r, j) = range bin r of observed beam j, bins
# uniform in range / max_range; `free` before the beam's hit bin, `hit` in it, `occluded` behind;
# a max-range reading (no return) is free all along. Image (1, bins, L) = (1, 64, 108) by default.
# Tokens = flattened CNN features ++ MLP(symlog(speed, steering, prev_action)) of model.enc_units.
defaults:
  - decoder: scan       # scan (recommended: what encoder=mlp does, so the encoders differ only in
                        # what they see) | image (a transposed-conv decoder of this raster)
  - _self_

_target_: f1exp.dreamer.lidar_encoders.PolarCNNEncoder
_partial_: true         # the world model adds obs_space, units (model.enc_units), norm, act, eps
lidar_key: lidar
lidar: ${env.lidar}     # beam geometry: beams, fov, downsample, max_range, offset
image:
  bins: 64              # range bins over [0, max_range): 30 m / 64 = 0.47 m each by default
  free: 0.0
  hit: 1.0
  occluded: 0.5         # behind the hit: unknown
cnn:                    # DreamerV3 CNN: per stage conv(stride) -> RMSNorm over channels -> SiLU
  depth: ${model.cnn_depth}   # scales with the size preset (conf/model/*.yaml)
  mults: [2, 4, 8, 16]  # channels = depth x mult, doubling per stage (DreamerV3 paper)
  kernel: 4
  stride: 2             # 64 x 108 -> 32 x 54 -> 16 x 27 -> 8 x 13 -> 4 x 6
vector:                 # the other 1-D keys, as encoder=mlp treats them
  layers: 3
  symlog: true
  keys: null            # null = every 1-D observation key except lidar_key
