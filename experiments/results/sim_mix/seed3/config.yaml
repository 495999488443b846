seed: 3
device: auto
checkpoint: null
resume: null
init_from: experiments/results/head_to_head_mujoco/agent.pt
init_optimizer: false
init_replay: false
track:
  spacing: 0.25
  width_tolerance: 0.05
  gap_share: 0.4
  min_half_width: 0.3
  project_window: 3.0
  _target_: f1exp.tracks.random_circuit
  seed: 0
  length:
  - 200.0
  - 600.0
  width:
  - 1.7
  - 2.6
  hairpin_radius:
  - 0.4
  - 3.0
  main_straight:
  - 15.0
  - 110.0
  corner_radius:
  - 1.5
  - 15.0
  corner_angle:
  - 0.3
  - 2.0
  hairpin_angle:
  - 1.6
  - 2.8
  short_straight:
  - 1.0
  - 20.0
  left_share: 0.7
  min_radius: 0.35
  min_gap: 0.2
  neighbour_arc: 12.0
  transition: 0.3
  sample_spacing: 0.1
  max_tries: 200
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
    v_max: 8.0
  speed_scale: 8.0
  start:
    mode: fixed
    s: 0.0
    lateral: 0.0
    speed: 0.0
  new_track_each_episode: true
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
  opponents:
  - - agent: pure_pursuit
      speed_scale: 0.8
    - agent: pure_pursuit
      speed_scale: 0.875
    - agent: pure_pursuit
      speed_scale: 0.95
    - agent: ftg
  learner_start: back
  opponent_drivers:
    _target_: f1exp.agents.drivers.build_drivers
    _partial_: true
  opponent_envs:
    _target_: f1exp.agents.drivers.driver_envs
    _partial_: true
  circuits: null
  seeds: 1
  out: null
reward:
  terms:
    progress:
      _target_: f1exp.envs.rewards.DistanceReward
      weight: 1.25
    collision: null
    action_rate:
      _target_: f1exp.envs.rewards.ActionRatePenalty
      weight: 0.01
    crash:
      _target_: f1exp.envs.rewards.LapCollisionPenalty
      weight: 1.0
      lap_share: 0.5
      per_metre: ${..progress.weight}
    gap:
      _target_: f1exp.envs.rewards.GapReward
      weight: 0.625
    overtake:
      _target_: f1exp.envs.rewards.OvertakeBonus
      weight: 1.0
      bonus: 12.5
    contact:
      _target_: f1exp.envs.rewards.ContactPenalty
      weight: 1.0
      lap_share: 0.25
      per_metre: ${..progress.weight}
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
    latent: mode
    action: mean
    actor: raw
    speed_factor: 1.0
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
  imag_action_clip: false
  actor_ema:
    rate: 0.0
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
    lr: 4.0e-05
    eps: 1.0e-20
    beta1: 0.9
    beta2: 0.999
    warmup: 1000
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
  steps: 150000
  minutes: 60
  num_envs: 4
  start_mode: random
  workers: none
  sims:
  - mujoco
  - single_track
  worker_timeout: 60.0
  torch_threads: 1
  train_ratio: 48
  train_after: 20000
  prefill_steps: 0
  log_every: 1000
  eval_every: 5000
  checkpoint_every: 5000
  checkpoint_minutes: 30.0
  stop_signals:
  - SIGINT
  - SIGTERM
  - SIGUSR2
  second_ctrl_c_after: 1.0
  objective: progress
  eval:
    tracks:
    - generator@2147483648
    - generator@2147483649
    - generator@2147483650
    episodes: 1
    laps: 2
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
  min_mean_speed: 4.0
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
