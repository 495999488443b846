# Vector encoder (f1exp/dreamer/encoders.py MLPEncoder): symlog of the concatenated 1-D observation
# keys, then `layers` x (Linear, Norm, SiLU) of model.units.
name: mlp
layers: 3
symlog: true
keys: null      # null = every 1-D observation key (sorted); or a list of keys
