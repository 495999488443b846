"""Between ROS message fields and f1exp's numbers: stamps and planar orientations."""

from __future__ import annotations

import math
from typing import Any

NANOSECONDS_PER_SECOND = 1_000_000_000


def time_msg(msgs: Any, seconds: float) -> Any:
    """builtin_interfaces/Time for `seconds` since the epoch (nanosec always in [0, 1e9))."""
    total = int(round(seconds * NANOSECONDS_PER_SECOND))
    sec, nanosec = divmod(total, NANOSECONDS_PER_SECOND)
    return msgs.Time(sec=int(sec), nanosec=int(nanosec))


def seconds(stamp: Any) -> float:
    return stamp.sec + stamp.nanosec / NANOSECONDS_PER_SECOND


def quaternion_msg(msgs: Any, yaw: float) -> Any:
    """A rotation by `yaw` about +z (the only rotation a planar car has)."""
    return msgs.Quaternion(x=0.0, y=0.0, z=math.sin(0.5 * yaw), w=math.cos(0.5 * yaw))


def yaw_of(q: Any) -> float:
    """The heading of a quaternion: its rotation about z (REP 103 yaw), in (-pi, pi]."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
