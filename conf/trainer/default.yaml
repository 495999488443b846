defaults:
  - /agent@prefill.ftg: ftg   # the prefill driver's settings = conf/agent/ftg.yaml

# The shared trainer (f1exp/train.py). Counts are env steps unless they say updates.
steps: 100000
num_envs: 4
start_mode: random       # env.start.mode of the training envs (evaluation starts as eval.start says)
workers: none            # none: envs in this process; process: one worker process per env
worker_timeout: 60.0     # s a worker may take for one step or reset before it counts as hung
torch_threads: auto      # auto = every core this process may use
train_ratio: 48          # replayed steps per env step (updates per env step = ratio / (B x T))
train_after: 2000        # replayed steps needed before the first update
prefill:
  steps: 5000            # env steps driven by the prefill policy before the agent acts
  policy: ftg            # ftg (with action noise) or random (smoothed uniform)
  noise: 0.3             # std of the Gaussian noise on FTG's normalised actions
  smoothing: 0.8         # random policy: weight of the previous action
log_every: 1000
eval_every: 5000
checkpoint_every: 10000
eval:
  tracks: [train]        # train | <conf/track option> | csv:PATH
  episodes: 1
  laps: 1
