# Vector encoder (f1exp/dreamer/encoders.py MLPEncoder): symlog of the concatenated 1-D observation
# keys, then `layers` x (Linear, Norm, SiLU) of model.enc_units.
defaults:
  - decoder: scan       # what the world model reconstructs (conf/encoder/decoder/)
  - _self_

_target_: f1exp.dreamer.encoders.MLPEncoder
_partial_: true         # the world model adds obs_space, units (model.enc_units), norm, act, eps
layers: 3
symlog: true
keys: null      # null = every 1-D observation key (sorted); or a list of keys
