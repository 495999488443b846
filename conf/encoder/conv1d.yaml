# 1-D CNN over the beams of the LiDAR scan itself (f1exp/dreamer/lidar_encoders.py
# ScanConv1dEncoder): the normalised ranges (1, L) as a one-channel signal, filters shared along
# the beams. Cheap: no raster. Tokens = flattened CNN features ++ MLP(symlog(other keys)).
defaults:
  - decoder: scan       # scan (recommended: what encoder=mlp does, so the encoders differ only in
                        # what they see) | image (a transposed-conv decoder of this raster)
  - _self_

_target_: f1exp.dreamer.lidar_encoders.ScanConv1dEncoder
_partial_: true         # the world model adds obs_space, units (model.enc_units), norm, act, eps
lidar_key: lidar
lidar: ${env.lidar}     # beam geometry: beams, fov, downsample, max_range, offset
cnn:                    # DreamerV3 CNN: per stage conv(stride) -> RMSNorm over channels -> SiLU
  depth: ${model.cnn_depth}   # scales with the size preset (conf/model/*.yaml)
  mults: [2, 4, 8, 16]  # channels = depth x mult, doubling per stage
  kernel: 5
  stride: 2             # 108 -> 54 -> 27 -> 14 -> 7 beams
vector:                 # the other 1-D keys, as encoder=mlp treats them
  layers: 3
  symlog: true
  keys: null            # null = every 1-D observation key except lidar_key
