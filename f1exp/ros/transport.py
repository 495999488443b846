"""What the nodes need from a ROS 2 middleware, and the choice between rclpy and Cyclone DDS.

Node logic (driver, bridge, RosBackend) only sees this interface and the message classes in
`transport.msgs` (LaserScan, Odometry, AckermannDriveStamped, ... built by keyword, read by
attribute), so the same code runs under rclpy and under the ROS-free DDS transport.
"""

from __future__ import annotations

import importlib.util
import time
from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import Any

from f1exp.ros.settings import QosProfile

# Simulated time (use_sim_time): the topic and QoS every ROS 2 node's time source uses.
CLOCK_TOPIC = "/clock"
CLOCK_QOS = QosProfile("best_effort", 1, "volatile")


class Transport(ABC):
    msgs: Any  # namespace of message classes, named as in ROS (msgs.LaserScan, msgs.Header, ...)
    domain_id: int

    @abstractmethod
    def publisher(self, topic: str, msg_type: type, qos: QosProfile) -> Callable[[Any], None]:
        """A function that publishes one message of `msg_type` on the ROS topic `topic`."""

    @abstractmethod
    def subscribe(
        self, topic: str, msg_type: type, callback: Callable[[Any], None], qos: QosProfile
    ) -> None:
        """Call `callback(msg)` from `spin_once` for every message received on `topic`."""

    @abstractmethod
    def spin_once(self, timeout: float) -> None:
        """Wait up to `timeout` seconds for messages and run the callbacks of those that came."""

    def now(self) -> float:
        """Seconds since the epoch, for header stamps (the ROS clock where there is one)."""
        return time.time()

    def close(self) -> None:  # noqa: B027 - a transport without resources need not override it
        """Leave the ROS graph."""


def rclpy_available() -> bool:
    """Whether rclpy can be imported: ROS 2 sourced, or the `ros` group's wheels installed."""
    return importlib.util.find_spec("rclpy") is not None


def make_transport(
    kind: str, node_name: str, domain_id: int, use_sim_time: bool = False
) -> Transport:
    """`kind` = rclpy | dds | auto (rclpy where it imports, Cyclone DDS otherwise).

    With `use_sim_time`, `now()` follows the /clock topic (0 until its first message), as ROS 2
    nodes do.
    """
    if kind == "auto":
        kind = "rclpy" if rclpy_available() else "dds"
    if kind == "rclpy":
        try:
            from f1exp.ros.rclpy_transport import RclpyTransport
        except ImportError as e:
            raise RuntimeError(
                f"ros.transport=rclpy but rclpy does not import ({e}); source "
                "/opt/ros/humble/setup.bash or `uv sync --inexact --group ros`, or use "
                "ros.transport=dds"
            ) from e
        return RclpyTransport(node_name, domain_id, use_sim_time)
    if kind == "dds":
        try:
            from f1exp.ros.dds_transport import DdsTransport
        except ImportError as e:
            raise RuntimeError(
                f"ros.transport=dds needs Cyclone DDS for Python ({e}): pip install 'f1exp[dds]'"
            ) from e
        return DdsTransport(domain_id, use_sim_time)
    raise ValueError(f"ros.transport must be auto, rclpy or dds, got {kind!r}")


def spin(
    transport: Transport,
    period: float,
    on_tick: Callable[[], None],
    should_stop: Callable[[], bool],
    clock: Callable[[], float] = time.monotonic,
) -> None:
    """Serve callbacks, and call `on_tick` every `period` seconds, until `should_stop()`.

    After a stall longer than a period the schedule restarts from now instead of bursting
    through the missed ticks (a late watchdog or sim step is better than a flurry of them).
    """
    if period <= 0:
        raise ValueError(f"tick period must be > 0 s, got {period}")
    next_tick = clock() + period
    while not should_stop():
        now = clock()
        if now >= next_tick:
            on_tick()
            next_tick += period
            if next_tick < now:
                next_tick = now + period
        transport.spin_once(max(0.0, next_tick - clock()))


class StopOnSignal:
    """`should_stop` for `spin`: true once SIGINT or SIGTERM arrived (Ctrl-C, `kill`, launch)."""

    def __init__(self) -> None:
        import signal

        self.requested = False
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, self._request)

    def _request(self, signum, frame) -> None:
        self.requested = True

    def __call__(self) -> bool:
        return self.requested
