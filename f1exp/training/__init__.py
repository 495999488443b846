"""Training: the loop over any learner (trainer.py; the learner protocol is
f1exp/learners/protocol.py), the collector and prefill policies that feed the learner,
periodic evaluation, the run's checkpoint, the TensorBoard logger and the log/eval/checkpoint
schedule. `f1exp-train` (f1exp/train.py) is the entry point."""
