# ROS 2 deployment (f1exp-drive, f1exp-sim-bridge, sim=ros): f1tenth_gym_ros topic names and frames.
transport: auto          # rclpy | dds (cyclonedds, no ROS needed) | auto: rclpy where it imports, else dds
domain_id: null          # null: ROS_DOMAIN_ID from the environment (0 when unset), as ROS 2 does
use_sim_time: false      # true: header stamps from /clock (0 until it comes), as ROS 2's parameter
# Whose topics and frames f1exp-drive uses: ego (topics, frames below) | opp (the second car
# of f1tenth_gym_ros and of `f1exp-sim-bridge ros.bridge.cars=2`: ros.opp's in their place)
car: ego
topics:                        # the ego car's, and the shared ones
  scan: /scan                  # sensor_msgs/LaserScan, sim/car -> driver
  odom: /ego_racecar/odom      # nav_msgs/Odometry, sim/car -> driver
  drive: /drive                # ackermann_msgs/AckermannDriveStamped, driver -> sim/car
  opp_odom: /ego_racecar/opp_odom  # nav_msgs/Odometry of the other car (two cars), sim -> nodes
  initialpose: /initialpose    # geometry_msgs/PoseWithCovarianceStamped: reset (rviz "2D Pose Estimate")
  reset: /f1exp/reset          # std_msgs/Empty: forget the policy's recurrent state
frames:
  map: map
  base_link: ego_racecar/base_link
  laser: ego_racecar/laser
# The opponent car (f1tenth_gym_ros sim.yaml, num_agent: 2): what differs from the ego's.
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
  # Publishers are reliable: compatible with both reliable and best-effort subscribers.
  publish: {reliability: reliable, depth: 10, durability: volatile}
  # Streams (scan, odom, drive) are best-effort, newest only: compatible with any publisher,
  # and a late node never works through a backlog of stale scans.
  stream: {reliability: best_effort, depth: 1, durability: volatile}
  # One-off requests (reset, initialpose) must not be lost.
  event: {reliability: reliable, depth: 10, durability: volatile}
driver:
  node_name: f1exp_driver
  watchdog_timeout: 0.1    # s without a usable scan -> speed 0
  watchdog_period: 0.01    # s between watchdog checks (stop latency <= timeout + period)
  scan_mismatch: resample  # resample | refuse: scans whose beams differ from env.lidar's
  # rad: largest beam-angle error still taken as the model's beams. 0.005 admits
  # f1tenth_gym_ros, whose advertised increment fov/beams puts its last beam 0.0044 rad off
  # the model's fov/(beams - 1) spacing (less than a beam: 4.7 / 1079 = 0.0044 rad).
  angle_tolerance: 0.005
  max_speed: null          # m/s cap on published speed (null: vehicle.v_max); for first runs on a car
  # torch threads of a neural policy (null: torch's default). One thread is the fastest for a
  # batch-1 policy step here and leaves the other cores to DDS and the LiDAR driver.
  torch_threads: 1
  # Scheduling priority of the node's process (null: inherit). Negative = more CPU priority
  # (needs root or CAP_SYS_NICE): on a loaded computer the scan-to-command path is then rarely
  # preempted, which is what bounds its p99 latency; e.g. -10 on the car.
  nice: null
bridge:
  node_name: f1exp_sim_bridge
  rate: 1.0                # sim seconds per wall second (> 1: faster than real time)
  duration: null           # s of sim time to serve, then exit (null: until Ctrl-C)
  report_every: 5.0        # s of sim time between progress log lines
  clock: false             # publish /clock (rosgraph_msgs/Clock) with the scans' stamps, for use_sim_time nodes
  # 1: the ego car alone; 2: the opponent too, on ros.opp's topics (f1tenth_gym_ros's
  # num_agent). Two cars start on the race's grid (race.grid, the ego on pole), each one's scan
  # sees the other's body, and /initialpose moves the ego, stopping the opponent where it is.
  cars: 1
