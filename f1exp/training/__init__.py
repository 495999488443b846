"""Training: the loop (trainer.py), the collector and prefill policies that fill the replay,
periodic evaluation, the run's checkpoint, the TensorBoard logger and the log/eval/checkpoint
schedule. `f1exp-train` (f1exp/train.py) is the entry point."""
