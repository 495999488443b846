# DreamerV3 size12m (reference configs.yaml): RSSM deter 2048, hidden 256, 32 x 16 latents, MLPs 256.
# At this size agent.compute_world_model=true (the world model in bfloat16 too) makes updates
# faster (README Results, update cost); the smaller presets gain nothing from it.
deter: 2048
hidden: 256
stoch: 32
classes: 16
units: 256
enc_units: 256
dec_units: 256
blocks: 8
cnn_depth: 16    # LiDAR image CNNs: channels = cnn_depth x encoder.cnn.mults (reference depth)
