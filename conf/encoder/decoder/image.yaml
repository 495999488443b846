# LiDAR image encoders only (cnn_polar, cnn_bev, conv1d): a transposed-conv decoder predicts the
# encoder's own raster of the scan (loss summed over pixels), the MLP decoder the other keys.
# Choose it with encoder/decoder=image.
_target_: f1exp.dreamer.lidar_decoders.LidarImageDecoder
_partial_: true
image_loss: bce         # bce (logits of the pixel values, soft targets) | mse
