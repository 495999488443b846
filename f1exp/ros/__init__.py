"""ROS 2 deployment: the driver node, the simulator bridge and `sim=ros` (see README.md here).

Middleware is imported lazily: `rclpy` only by rclpy_transport.py, `cyclonedds` only by
dds_transport.py and dds_msgs.py, so the rest of f1exp (and this package's node logic) needs
neither. Entry points: `f1exp.ros.drive:main` (run_driver) and `f1exp.ros.bridge:main`
(run_bridge).
"""
