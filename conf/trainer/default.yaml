# The shared trainer (f1exp/training/trainer.py). Counts are env steps unless they say updates.
steps: 100000
# A wall-clock budget beside `steps`: the run ends (final evaluation, checkpoint) at whichever
# comes first; minutes of training over every session of a resumed run. null: steps only.
# Comparisons at equal training time (sweeps/learners.yaml) set it.
minutes: null
num_envs: 4
start_mode: random       # env.start.mode of the training envs (evaluation starts as eval.start says)
workers: none            # none: envs in this process; process: one worker process per env
# null: every env runs `sim`; a list of conf/sim/ options ([single_track, mujoco]): env i runs
# sims[i % len] (a name listed twice gets twice the envs), and the periodic evaluation drives each
# track on each listed simulator once (f1exp/training/sim_mix.py)
sims: null
worker_timeout: 60.0     # s a worker may take for one step or reset before it counts as hung
torch_threads: auto      # auto = the cores this process may use, divided among the sweep's jobs
                         # side by side (hydra/launcher=joblib) and less one per env worker
train_ratio: 48          # replayed steps per env step (updates per env step = ratio / (B x T))
train_after: 2000        # replayed steps needed before the first update
prefill_steps: 5000      # env steps driven by the prefill policy (`prefill=` group) first
log_every: 1000
eval_every: 5000
checkpoint_every: 10000  # checkpoint.pt every this many env steps ...
checkpoint_minutes: 30.0 # ... or wall-clock minutes, whichever comes first (null: steps only)
# Signals that stop the run cleanly (finish the update, checkpoint, exit 128 + signal): Ctrl-C,
# what SLURM / docker stop send, and what submitit has SLURM send before a time-out (the
# job is then requeued and resumes: hydra/launcher=submitit_slurm)
stop_signals: [SIGINT, SIGTERM, SIGUSR2]
# s: a second Ctrl-C this long after the first stops at once, without a checkpoint; sooner it is
# the same Ctrl-C arriving twice (under `uv run` the terminal's and the one uv forwards)
second_ctrl_c_after: 1.0
# What f1exp-train returns to a sweeper, from the final evaluation: progress (mean laps driven,
# higher is better) or lap_time (mean lap time in s, eval.time_limit for a run without a lap;
# lower is better)
objective: progress
eval:
  tracks: [train]        # train | <conf/track option> | csv:PATH
  episodes: 1
  laps: 1
  video: false           # a GIF of the first track's best episode in TensorBoard's images
                         # (eval/video; frames and GIF as eval.video_* and eval.gif_* say)
