# DreamerV3 size12m (reference configs.yaml): RSSM deter 2048, hidden 256, 32 x 16 latents, MLPs 256.
deter: 2048
hidden: 256
stoch: 32
classes: 16
units: 256
enc_units: 256
dec_units: 256
blocks: 8
cnn_depth: 16    # LiDAR image CNNs: channels = cnn_depth x encoder.cnn.mults (reference depth)
