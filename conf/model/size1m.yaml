# DreamerV3 size1m (reference configs.yaml): RSSM deter 512, hidden 64, 32 x 4 latents, MLPs 64.
deter: 512      # deterministic GRU state
hidden: 64      # RSSM hidden layers
stoch: 32       # categorical latent variables
classes: 4      # classes per latent variable
units: 64       # reward, continue, actor and critic MLPs
enc_units: 64   # encoder MLP (the reference uses units for every MLP)
dec_units: 64   # decoder MLP
blocks: 8       # block-diagonal GRU blocks
cnn_depth: 4    # LiDAR image CNNs: channels = cnn_depth x encoder.cnn.mults (reference depth)
