hydra:
  run:
    dir: runs/${hydra.job.name}/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: /work/runs/learners
    subdir: ${hydra.job.num}_${hydra.job.override_dirname}
  launcher:
    _target_: hydra_plugins.f1exp_launchers.joblib_stop.StoppingJoblibLauncher
    n_jobs: ${f1exp_cores:}
    backend: null
    prefer: processes
    require: null
    verbose: 0
    timeout: null
    pre_dispatch: 2*n_jobs
    batch_size: auto
    temp_folder: null
    max_nbytes: null
    mmap_mode: r
  sweeper:
    _target_: hydra._internal.core_plugins.basic_sweeper.BasicSweeper
    max_batch_size: null
    params:
      agent: dreamer,sac,ppo
      seed: 0,1,2
  help:
    app_name: f1exp-${hydra.job.name}
    header: ${f1exp_about:${hydra.job.name}}
    footer: 'Any key of the config below can be overridden (key=value); -m runs a
      sweep (seed=0,1,2).

      Launchers: hydra/launcher=joblib | submitit_local | submitit_slurm | ray (uv
      run --extra ray).

      A sweep''s report: f1exp-report SWEEP_DIR [--group KEY]. README.md has the rest.'
    template: '${hydra.help.header}


      == Configuration groups ==

      Choose one option each (group=option):


      $APP_CONFIG_GROUPS


      == Experiment presets ==

      ${f1exp_presets:experiments}


      == Sweep presets ==

      ${f1exp_presets:sweeps}


      == Config ==

      $CONFIG


      ${hydra.help.footer}'
  hydra_help:
    template: 'Hydra (${hydra.runtime.version})

      See https://hydra.cc for more info.


      == Flags ==

      $FLAGS_HELP


      == Configuration groups ==

      Compose your configuration from those groups (For example, append hydra/job_logging=disabled
      to command line)


      $HYDRA_CONFIG_GROUPS


      Use ''--cfg hydra'' to Show the Hydra config.

      '
    hydra_help: ???
  hydra_logging:
    version: 1
    formatters:
      simple:
        format: '[%(asctime)s][HYDRA] %(message)s'
    handlers:
      console:
        class: logging.StreamHandler
        formatter: simple
        stream: ext://sys.stdout
    root:
      level: INFO
      handlers:
      - console
    loggers:
      logging_example:
        level: DEBUG
    disable_existing_loggers: false
  job_logging:
    version: 1
    formatters:
      simple:
        format: '[%(asctime)s][%(name)s][%(levelname)s] - %(message)s'
    handlers:
      console:
        class: logging.StreamHandler
        formatter: simple
        stream: ext://sys.stdout
      file:
        class: logging.FileHandler
        formatter: simple
        filename: ${hydra.runtime.output_dir}/${hydra.job.name}.log
    root:
      level: INFO
      handlers:
      - console
      - file
    disable_existing_loggers: false
  env: {}
  mode: MULTIRUN
  searchpath:
  - file://${oc.env:F1EXP_ROOT,.}
  callbacks:
    sweep_report:
      _target_: f1exp.sweep.callbacks.SweepReport
      confidence: 0.95
      resamples: 10000
      seed: 0
      min_runs: 3
  output_subdir: .hydra
  overrides:
    hydra:
    - hydra.sweep.dir=/work/runs/learners
    task:
    - sweeps=learners
  job:
    name: train
    chdir: false
    override_dirname: ''
    id: ???
    num: ???
    config_name: config
    env_set: {}
    env_copy: []
    config:
      override_dirname:
        kv_sep: '='
        item_sep: __
        exclude_keys:
        - sweeps
        - experiments
        - resume
  runtime:
    version: 1.3.8
    version_base: '1.3'
    cwd: /work/main
    config_sources:
    - path: hydra.conf
      schema: pkg
      provider: hydra
    - path: /work/main/conf
      schema: file
      provider: main
    - path: /work/main
      schema: file
      provider: hydra.searchpath in main
    - path: ''
      schema: structured
      provider: schema
    output_dir: ???
    choices:
      sweeps: learners
      experiments: null
      hydra: default
      ros: default
      logger: tensorboard
      eval: default
      prefill: ftg
      agent@prefill.base: ftg
      trainer: default
      encoder: mlp
      encoder/decoder: scan
      model: cpu
      agent: dreamer
      reward: progress
      race: default
      env: default
      randomize: none
      vehicle: f1tenth
      sim: mujoco
      sim/walls: default
      track: random
      track/geometry@track: default
      experiments/agents: None_dreamer
      hydra/env: default
      hydra/callbacks: null
      hydra/job_logging: default
      hydra/hydra_logging: default
      hydra/hydra_help: default
      hydra/help: default
      hydra/sweeper: basic
      hydra/launcher: joblib
      hydra/output: default
  verbose: false
seed: 0
device: auto
checkpoint: null
resume: null
init_from: null
track:
  spacing: 0.25
  width_tolerance: 0.05
  gap_share: 0.4
  min_half_width: 0.3
  project_window: 3.0
  _target_: f1exp.tracks.random_track
  seed: 31
  length: 80.0
  width: 2.2
  min_radius: 3.0
  min_gap: 1.0
  min_turn: 0.8
  harmonics: 4
  curvature_spread: 1.0
  samples: 4096
  max_tries: 100
  mirror_probability: 0.5
sim:
  walls:
    _target_: f1exp.sim.scene.WallSpec
    height: 0.3
    thickness: 0.05
    ray_geoms: mesh
    segments_per_mesh: 10
    friction: 0.5
  _target_: f1exp.sim.mujoco_backend.MujocoBackend
  _partial_: true
  timestep: 0.005
  control_dt: 0.04
  integrator: implicitfast
  gravity: 9.81
  lidar_height: 0.1
  lidar_near_range: 5.0
  lidar_caster: planar
  car:
    _target_: f1exp.sim.mujoco_car.CarSpec
    track_width: 0.26
    wheel_radius: 0.05
    wheel_mass: 0.1
    knuckle_mass: 0.02
    body_height: 0.1
    ground_clearance: 0.02
    steer_kp: 20.0
    steer_damping: 0.35
    steer_armature: 0.001
    speed_gain: 4.755
vehicle:
  _target_: f1exp.sim.vehicle.VehicleParams
  mu: 1.0489
  C_Sf: 4.718
  C_Sr: 5.4562
  lf: 0.15875
  lr: 0.17145
  h: 0.074
  m: 3.74
  I: 0.04712
  s_min: -0.4189
  s_max: 0.4189
  sv_min: -3.2
  sv_max: 3.2
  v_switch: 7.319
  a_max: 9.51
  v_min: -5.0
  v_max: 20.0
  width: 0.31
  length: 0.58
  body_offset: 0.1651
randomize:
  _target_: f1exp.sim.randomize.DomainRandomizer
  ranges: {}
env:
  lidar:
    beams: 1080
    fov: 4.7
    max_range: 30.0
    min_range: 0.0
    noise_std: 0.01
    offset: 0.275
    downsample: 10
  action:
    steer_max: ${vehicle.s_max}
    v_min: 0.5
    v_max: 5.0
  speed_scale: 5.0
  start:
    mode: fixed
    s: 0.0
    lateral: 0.0
    speed: 0.0
  new_track_each_episode: false
  terminate_on_collision: true
  time_limit: 60.0
  min_mean_speed: 1.0
  max_laps: null
  wrong_way:
    distance: 2.0
    terminate: true
race:
  cars: 2
  contact: end
  contact_penalty: 1.0
  fault_speed: 0.05
  grid:
    behind: 0.5
    spacing: 1.5
    stagger: 0.3
    order: listed
  drivers: []
  laps: 2
  grace: 10.0
  time_limit: auto
  min_mean_speed: 1.0
  overtake_margin: 0.5
  opponents: []
  opponent_drivers:
    _target_: f1exp.agents.drivers.build_drivers
    _partial_: true
  circuits: null
  seeds: 1
  out: null
reward:
  terms:
    progress:
      _target_: f1exp.envs.rewards.ProgressReward
      weight: 100.0
    collision:
      _target_: f1exp.envs.rewards.CollisionPenalty
      weight: 1.0
      penalty: 10.0
    action_rate:
      _target_: f1exp.envs.rewards.ActionRatePenalty
      weight: 0.01
agent:
  name: dreamer
  learner:
    _target_: f1exp.dreamer.learner.DreamerLearner
    _partial_: true
  policy:
    _target_: f1exp.dreamer.policy.DreamerPolicy.from_checkpoint
    _partial_: true
    path: ${checkpoint}
    frozen: true
    latent: sample
    action: mean
  replay:
    capacity: 1000000
    batch: 16
    length: 64
    lidar_key: lidar
  norm: rms
  norm_eps: 0.0001
  act: silu
  rssm:
    unimix: 0.01
    free_nats: 1.0
    imglayers: 2
    obslayers: 1
    dynlayers: 1
    batched_weight_grad: true
  decoder:
    layers: 3
    outscale: 1.0
  reward_head:
    layers: 1
    outscale: 0.0
  continue_head:
    layers: 1
    outscale: 1.0
  twohot:
    bins: 255
    limit: 20.0
  actor:
    layers: 3
    outscale: 0.01
    minstd: 0.1
    maxstd: 1.0
  critic:
    layers: 3
    outscale: 0.0
  loss_scales:
    rec: 1.0
    rew: 1.0
    con: 1.0
    dyn: 1.0
    rep: 0.1
    policy: 1.0
    value: 1.0
    repval: 0.3
  imag_length: 15
  imag_last: 32
  horizon: 333
  contdisc: true
  lam: 0.95
  actent: 0.0003
  actor_grad: backprop
  actor_input_grad: false
  slowreg: 1.0
  slowtar: false
  slow_critic:
    rate: 0.02
    every: 1
  retnorm:
    rate: 0.01
    limit: 1.0
    perclo: 5.0
    perchi: 95.0
  reward_grad: true
  repval_loss: true
  repval_grad: true
  opt:
    lr: 0.0001
    eps: 1.0e-20
    beta1: 0.9
    beta2: 0.999
    warmup: 300
    clip: agc
    agc: 0.3
    agc_pmin: 0.001
    max_norm: 100.0
  compute_dtype: auto
  compute_world_model: auto
  dtype_probe:
    length: 16
    imag_length: 2
    warmup: 0
    repeats: 3
    seconds: 2.0
    margin: 0.05
    seed: 0
  compile: true
  compile_after: 50
  compile_mlps: true
  cpu_memory:
    retain: true
    mmap_threshold: 1073741824
    trim_threshold: 2147483648
    top_pad: 268435456
model:
  deter: 512
  hidden: 64
  stoch: 32
  classes: 8
  units: 64
  enc_units: 256
  dec_units: 256
  blocks: 8
  cnn_depth: 4
encoder:
  decoder:
    _target_: f1exp.dreamer.decoders.MLPDecoder
    _partial_: true
  _target_: f1exp.dreamer.encoders.MLPEncoder
  _partial_: true
  layers: 3
  symlog: true
  keys: null
trainer:
  steps: 10000000
  minutes: 22
  num_envs: 4
  start_mode: random
  workers: none
  worker_timeout: 60.0
  torch_threads: auto
  train_ratio: 48
  train_after: 2000
  prefill_steps: 5000
  log_every: 1000
  eval_every: 5000
  checkpoint_every: 10000
  checkpoint_minutes: 30.0
  stop_signals:
  - SIGINT
  - SIGTERM
  - SIGUSR2
  second_ctrl_c_after: 1.0
  objective: progress
  eval:
    tracks:
    - train
    episodes: 1
    laps: 1
    video: false
prefill:
  base:
    name: ftg
    policy:
      _target_: f1exp.agents.ftg.FollowTheGap
      _partial_: true
      field_of_view: 3.3
      bubble_radius: 0.45
      disparity_threshold: 0.5
      gap_threshold: 1.5
      aim_window: 1.0
      steer_gain: 1.2
      speed_max: 4.0
      speed_min: 1.5
      corner_slowdown: 0.8
      brake_distance: 6.0
  _target_: f1exp.training.prefill.NoisyPolicy
  _partial_: true
  noise: 0.3
eval:
  episodes: 3
  laps: 2
  time_limit: auto
  min_mean_speed: 1.0
  start:
    mode: fixed
    s: 0.0
    lateral: 0.0
  num_envs: 1
  workers: none
  render_png: true
  objective: progress
  video: false
  video_dir: null
  video_name: '{track}_{episode}'
  video_view: follow
  video_window: 20.0
  video_width: 640
  video_height: 480
  video_margin_px: 10
  video_fps: 25
  video_quality: 5
  video_preset: veryfast
  video_rays: 20
  video_font_px: 18
  gif: true
  gif_fps: 10
  gif_scale: 0.5
  gif_max_seconds: 30.0
logger:
  _target_: f1exp.training.tensorboard.TensorBoardLogger
  _partial_: true
  dir: tb
  flush_secs: 10
  bar_seconds: 1.0
ros:
  transport: auto
  domain_id: null
  use_sim_time: false
  car: ego
  topics:
    scan: /scan
    odom: /ego_racecar/odom
    drive: /drive
    opp_odom: /ego_racecar/opp_odom
    initialpose: /initialpose
    reset: /f1exp/reset
  frames:
    map: map
    base_link: ego_racecar/base_link
    laser: ego_racecar/laser
  opp:
    topics:
      scan: /opp_scan
      odom: /opp_racecar/odom
      drive: /opp_drive
      opp_odom: /opp_racecar/opp_odom
    frames:
      base_link: opp_racecar/base_link
      laser: opp_racecar/laser
  qos:
    publish:
      reliability: reliable
      depth: 10
      durability: volatile
    stream:
      reliability: best_effort
      depth: 1
      durability: volatile
    event:
      reliability: reliable
      depth: 10
      durability: volatile
  driver:
    node_name: f1exp_driver
    watchdog_timeout: 0.1
    watchdog_period: 0.01
    scan_mismatch: resample
    angle_tolerance: 0.005
    max_speed: null
    torch_threads: 1
    nice: null
  bridge:
    node_name: f1exp_sim_bridge
    rate: 1.0
    duration: null
    report_every: 5.0
    clock: false
    cars: 1
