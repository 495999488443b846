# 1-D CNN over the beams of the LiDAR scan itself (f1exp/dreamer/lidar_encoders.py
# ScanConv1dEncoder): the normalised ranges (1, L) as a one-channel signal, filters shared along
# the beams. Cheap: no raster. Tokens = flattened CNN features ++ MLP(symlog(other keys)).
name: conv1d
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
decoder:
  # scan: the MLP decoder predicts symlog(scan) and the other keys (symlog MSE; recommended).
  # image: a transposed 1-D conv decoder predicts the scan profile (image_loss summed over beams).
  target: scan
  image_loss: bce       # target=image only: bce (logits, soft targets) | mse
