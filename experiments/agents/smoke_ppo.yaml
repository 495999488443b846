# @package _global_
# experiments=smoke with agent=ppo: rollouts short enough for a few updates in 400 env steps
agent:
  algorithm:
    n_steps: 64        # x trainer.num_envs (2) = 128 rows: 3 rollouts in the run
    batch_size: 32
    n_epochs: 2
