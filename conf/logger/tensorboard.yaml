# TensorBoard event files under <run dir>/<dir> (f1exp/training/tensorboard.py), and the console
# progress bar. The trainer adds run_dir, total_steps and start_step.
_target_: f1exp.training.tensorboard.TensorBoardLogger
_partial_: true
dir: tb
flush_secs: 10
bar_seconds: 1.0   # the progress bar redraws at most this often (it moves every env step)
