# What the world model reconstructs: every 1-D key the encoder reads, the scan included, by an MLP
# predicting symlog(observation) (squared error summed over each key's dims; reference symlog_mse).
# The world model adds feat_dim, obs_space, encoder, units, layers, norm, act, eps, outscale.
_target_: f1exp.dreamer.decoders.MLPDecoder
_partial_: true
