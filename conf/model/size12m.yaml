# DreamerV3 size12m (reference configs.yaml): RSSM deter 2048, hidden 256, 32 x 16 latents, MLPs 256.
# At this size the world model in bfloat16 too makes updates faster on CPUs with AMX or AVX-512
# BF16 (README Results, update cost): agent.compute_world_model=auto finds and takes it.
deter: 2048
hidden: 256
stoch: 32
classes: 16
units: 256
enc_units: 256
dec_units: 256
blocks: 8
cnn_depth: 16    # LiDAR image CNNs: channels = cnn_depth x encoder.cnn.mults (reference depth)
