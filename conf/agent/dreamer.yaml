# DreamerV3 (f1exp/dreamer). Defaults = danijar/dreamerv3 configs.yaml where it has the value.
# Sizes are the `model` group (cpu | size1m | size12m), the observation encoder the `encoder` group.
# The train ratio (replayed steps per env step) is trainer.train_ratio; f1exp.dreamer.Ratio turns
# it into updates: train_ratio / (replay.batch x replay.length) per env step.
name: dreamer
learner:                # what f1exp-train trains: the learner protocol (f1exp/learners/protocol.py);
                        # the trainer adds cfg, obs_space, act_space, device
  _target_: f1exp.dreamer.learner.DreamerLearner
  _partial_: true
policy:                 # what f1exp-eval and f1exp-drive drive with: the checkpoint's agent
  _target_: f1exp.dreamer.policy.DreamerPolicy.from_checkpoint
  _partial_: true
  path: ${checkpoint}
  frozen: true          # the per-scan half as a frozen TorchScript graph (same numbers, faster); false: eager
  # Driving (evaluation, the car): every random number from the policy's own generator, seeded
  # with each evaluation episode's seed (f1exp/evaluation/episodes.py).
  latent: sample        # sample (the reference: the posterior's latent is sampled) | mode (its most
                        # likely class per variable: with action=mean, no random number at all)
  action: mean          # mean (the actor's mean; the reference samples) | sample
  actor: raw            # raw (the trained actor) | ema (its weights' moving average: needs
                        # agent.actor_ema.rate > 0 in training; the periodic evaluation too)
  speed_factor: 1.0     # the target speed sent is the actor's times this (a margin chosen at
                        # deployment; the world model is fed the action sent)
replay:
  capacity: 1000000     # stored env steps over all env streams (oldest dropped first)
  batch: 16             # sequences per update
  length: 64            # steps per sequence
  lidar_key: lidar      # stored as uint16 of the normalised range in [0, 1] (2 bytes per beam)
norm: rms               # rms | layer
norm_eps: 1.0e-4
act: silu
rssm:
  unimix: 0.01          # 1 % uniform mix of the latent categoricals
  free_nats: 1.0        # free bits of the dyn and rep KL terms
  imglayers: 2          # prior MLP layers
  obslayers: 1          # posterior MLP layers
  dynlayers: 1          # GRU input layers
  batched_weight_grad: true  # the filter's weight gradient in one pass over all T steps instead
                        # of T passes of B rows (same sum; f1exp/dreamer/loop_grad.py)
decoder: {layers: 3, outscale: 1.0}
reward_head: {layers: 1, outscale: 0.0}
continue_head: {layers: 1, outscale: 1.0}
twohot: {bins: 255, limit: 20.0}   # bins = symexp(linspace(-limit, limit, bins))
actor: {layers: 3, outscale: 0.01, minstd: 0.1, maxstd: 1.0}
critic: {layers: 3, outscale: 0.0}
loss_scales: {rec: 1.0, rew: 1.0, con: 1.0, dyn: 1.0, rep: 0.1, policy: 1.0, value: 1.0, repval: 0.3}
imag_length: 15         # imagination horizon
imag_last: 32           # imagine from the last K posterior steps of each sequence (0 = all T,
                        # the reference); 32 halves the actor-critic cost on CPU
horizon: 333            # discount gamma = 1 - 1 / horizon = 0.997
contdisc: true          # fold gamma into the continue target (reference), else discount returns
lam: 0.95               # lambda of the lambda-returns
actent: 3.0e-4          # entropy bonus of the actor
# reinforce: the current reference (REINFORCE for every action type); backprop: the gradient of
# the imagined return through the frozen world model (DreamerV3's first release for continuous
# actions, DreamerV1/V2), far lower variance, and what learns within a CPU budget here.
actor_grad: backprop
# backprop only: false = the actor reads imagined states under stop-gradient, actor(sg(feat)), as
# DreamerV3's first release and NM512; true = the gradient also flows through the actor's input
# into earlier imagined steps
actor_input_grad: false
# true: imagined actions are clipped to [-1, 1] before the world model steps on them, as the env
# clips what it executes (the actor's samples, mean + std x noise, reach past the bounds, where
# the replay holds no data and the model extrapolates); false: the reference (unclipped)
imag_action_clip: false
# A moving average of the actor's weights for acting (agent.policy.actor=ema), updated after every
# update: theta_ema += rate (theta - theta_ema); the data is collected with the actor itself.
# 0: none (the reference keeps none).
actor_ema: {rate: 0.0}
slowreg: 1.0            # critic regulariser towards the slow critic's prediction
slowtar: false          # reference: returns bootstrap from the fast critic; true = slow critic
slow_critic: {rate: 0.02, every: 1}
retnorm: {rate: 0.01, limit: 1.0, perclo: 5.0, perchi: 95.0}
reward_grad: true       # reward loss trains the representation
repval_loss: true       # critic also regresses the lambda-returns of the replayed sequences
repval_grad: true       # ... and that loss trains the representation
opt:
  lr: 1.0e-4            # reference 4e-5; 1e-4 learns within the CPU budget (README)
  eps: 1.0e-20
  beta1: 0.9            # momentum
  beta2: 0.999          # RMS
  warmup: 300           # updates of linear learning-rate warm-up from 0 (reference 1000)
  clip: agc             # agc (adaptive, per parameter) | global_norm | none
  agc: 0.3              # AGC: each tensor's gradient norm <= agc x max(agc_pmin, its norm)
  agc_pmin: 1.0e-3
  max_norm: 100.0       # clip: global_norm threshold (an alternative; the reference uses AGC)
compute_dtype: auto     # imagination + actor-critic matmuls: auto | float32 | bfloat16 (reference:
                        # bfloat16 compute, float32 parameters). auto: bfloat16 where it is faster
                        # on this machine (f1exp/dreamer/dtype_probe.py), never on a CPU without
                        # AMX or AVX-512 BF16, where every cast costs and nothing is gained
compute_world_model: auto  # auto | true | false. true: the world model's update in compute_dtype
                        # too, as the reference (the filter's weights cast once per sequence):
                        # faster at size12m, at the cpu preset slower on Intel AMX, faster on
                        # AMD Zen 5 (README Results, update cost); auto: where the probe finds
                        # it faster
# auto's choice and the probe's figures are logged, in TensorBoard (text compute_dtype, hparams)
# and run.json (details.compute), and kept in the checkpoint: resume= keeps it on the same machine
# (CPU model and class, torch threads) and decides again on another one.
dtype_probe:            # how auto decides, at the first update (the trainer: at start)
  length: 16            # steps of the world model's sequences (the real length scaled from
                        # these: every filter step is alike)
  imag_length: 2        # imagined steps, from the real batch x imag_last starts (scaled likewise)
  warmup: 0             # untimed rounds after each part's first run (which records its heavy
                        # ops and warms up allocations and kernels)
  repeats: 3            # timed rounds at least, each part once in every dtype (interleaved);
                        # medians
  seconds: 2.0          # more rounds while the timed ones took less (small models: quick, noisy)
  margin: 0.05          # a lower-precision setting must be this fraction faster to be taken:
                        # declining a smaller gain costs less than that, and the probe's noise
                        # on a shared machine is about as large
  seed: 0               # of the probe's random batch (its values do not change the cost)
compile: true           # torch.compile the RSSM loop bodies (f1exp/dreamer/rssm.py): on CPU about
                        # 1.5x faster bfloat16 updates (cpu preset 0.50-0.68 -> 0.33-0.39 s), 1.2x
                        # in float32 (experiments/results/bench_peers.txt);
                        # the first compiled update takes 30-60 s cold, 4-25 s from inductor's
                        # on-disk cache (~/.cache/f1exp/torchinductor); reported as
                        # train/compile_seconds. false: eager
compile_after: 50       # updates run eagerly before compiling (short runs and tests never compile)
compile_mlps: true      # also compile every MLP (encoder, decoder, heads) for the update, +5-15 s
                        # of compiling; faster at every preset measured (README Results, update cost)
cpu_memory:             # glibc malloc keeps freed memory (f1exp/dreamer/cpu_memory.py), CPU only
  retain: true
  mmap_threshold: 1073741824   # bytes: allocations below come from the heap
  trim_threshold: 2147483648   # bytes of free heap kept instead of returned to the OS
  top_pad: 268435456           # bytes the heap grows by at a time
