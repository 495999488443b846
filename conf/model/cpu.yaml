# CPU default (f1exp): sized for fast updates on 2 cores, see experiments/bench_train.py.
deter: 512
hidden: 64
stoch: 32
classes: 8
units: 64
enc_units: 256
dec_units: 256
blocks: 8
cnn_depth: 4     # LiDAR image CNNs: channels = cnn_depth x encoder.cnn.mults (reference size1m depth)
