"""ROS 2 through rclpy: a sourced ROS 2 (Humble or later), or the `ros` group's Jazzy wheels.

The node gets its own rclpy context, so several transports can live in one process (the bridge
and a RosBackend in a test, say). Stamps come from the node's clock, which follows /clock when
`use_sim_time` is set. ackermann_msgs comes from the ROS installation where it has the package,
else it is built once from its message definitions (f1exp.ros.rosidl_build).
"""

from __future__ import annotations

from collections.abc import Callable
from types import SimpleNamespace
from typing import Any

import rclpy
from builtin_interfaces.msg import Time
from geometry_msgs.msg import (
    Point,
    Pose,
    PoseWithCovariance,
    PoseWithCovarianceStamped,
    Quaternion,
    Twist,
    TwistWithCovariance,
    Vector3,
)
from nav_msgs.msg import Odometry
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Empty, Header

from f1exp.ros.rosidl_build import load_ackermann_msgs
from f1exp.ros.settings import QosProfile
from f1exp.ros.transport import Transport

NANOSECONDS = 1e-9
ackermann = load_ackermann_msgs()


def rclpy_qos(qos: QosProfile) -> QoSProfile:
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=qos.depth,
        reliability=ReliabilityPolicy.RELIABLE
        if qos.reliability == "reliable"
        else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL
        if qos.durability == "transient_local"
        else DurabilityPolicy.VOLATILE,
    )


class RclpyTransport(Transport):
    msgs = SimpleNamespace(
        Time=Time,
        Clock=Clock,
        Header=Header,
        Empty=Empty,
        Point=Point,
        Quaternion=Quaternion,
        Vector3=Vector3,
        Pose=Pose,
        PoseWithCovariance=PoseWithCovariance,
        PoseWithCovarianceStamped=PoseWithCovarianceStamped,
        Twist=Twist,
        TwistWithCovariance=TwistWithCovariance,
        Odometry=Odometry,
        LaserScan=LaserScan,
        AckermannDrive=ackermann.AckermannDrive,
        AckermannDriveStamped=ackermann.AckermannDriveStamped,
    )

    def __init__(self, node_name: str, domain_id: int, use_sim_time: bool = False) -> None:
        self.domain_id = domain_id
        self._context = Context()
        rclpy.init(context=self._context, domain_id=domain_id)
        self._node = rclpy.create_node(
            node_name,
            context=self._context,
            parameter_overrides=[Parameter("use_sim_time", Parameter.Type.BOOL, use_sim_time)],
        )
        self._executor = SingleThreadedExecutor(context=self._context)
        self._executor.add_node(self._node)

    def publisher(self, topic: str, msg_type: type, qos: QosProfile) -> Callable[[Any], None]:
        return self._node.create_publisher(msg_type, topic, rclpy_qos(qos)).publish

    def subscribe(
        self, topic: str, msg_type: type, callback: Callable[[Any], None], qos: QosProfile
    ) -> None:
        self._node.create_subscription(msg_type, topic, callback, rclpy_qos(qos))

    def spin_once(self, timeout: float) -> None:
        self._executor.spin_once(timeout_sec=timeout)

    def now(self) -> float:
        return self._node.get_clock().now().nanoseconds * NANOSECONDS

    def close(self) -> None:
        self._executor.remove_node(self._node)
        self._node.destroy_node()
        rclpy.shutdown(context=self._context)
