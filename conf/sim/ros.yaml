# sim=ros: the env drives any simulator speaking the F1TENTH ROS 2 topics of the `ros` group
# (f1tenth_gym_ros, or `f1exp-sim-bridge`), at the simulator's pace. Use with
# env.lidar.noise_std=0: the remote scan already is what a LiDAR reports.
# See f1exp/ros/sim_backend.py.
_target_: f1exp.ros.sim_backend.RosBackend
_partial_: true
ros: ${ros}              # topics, frames, QoS, transport, domain (conf/ros/default.yaml)
control_dt: 0.04         # s per env step (25 Hz, as sim=single_track)
# s: a scan stamped up to this much less than control_dt after the previous step's still ends
# the step (stamps are rounded; f1tenth_gym_ros publishes every 4 ms, so steps of 40-44 ms)
stamp_tolerance: 0.001
collision_range: null    # m: a beam shorter than this is a contact (null: vehicle.width / 2)
reset_tolerance: 0.05    # m from the requested pose at which a reset counts as done
resend_every: 0.5        # s: /initialpose is sent again while the car is not there yet
timeout: 5.0             # s without scan/odometry before step/reset raise TimeoutError
angle_tolerance: ${ros.driver.angle_tolerance}
node_name: f1exp_env
