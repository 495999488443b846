# @package _global_
# experiments=smoke with agent=td3: a replay the size of the run, small batches
agent:
  algorithm:
    buffer_size: 10000
    batch_size: 64
  updates_per_env_step: 0.5   # 150 gradient steps in the 300 after train_after
