# @package _global_
# experiments=smoke with agent=dreamer (conf/config.yaml picks it for the agent in use)
agent:
  compile: false   # its ~300 updates would wait longer for the compiler than they take
  compute_dtype: float32  # what auto takes for these small eager updates, without its probe
                          # (seconds of a one-minute run; tests/dreamer/test_dtype_probe.py)
  replay:
    batch: 4
    length: 16
    capacity: 10000
  opt:
    warmup: 10
