"""Our Cyclone DDS message types serialise exactly as ROS 2 does.

The reference is rosbags (an independent pure-Python CDR implementation with the ROS 2 Humble
message definitions); ackermann_msgs is not in its store, so it is registered from the published
.msg text. Messages are filled with non-trivial values and odd-length strings so that every
alignment rule of XCDR1 is exercised.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

pytest.importorskip("cyclonedds")
rosbags_typesys = pytest.importorskip("rosbags.typesys")

from f1exp.ros import dds_msgs as m  # noqa: E402

ACKERMANN_MSGS = {
    "ackermann_msgs/msg/AckermannDrive": (
        "float32 steering_angle\nfloat32 steering_angle_velocity\nfloat32 speed\n"
        "float32 acceleration\nfloat32 jerk\n"
    ),
    "ackermann_msgs/msg/AckermannDriveStamped": "std_msgs/Header header\nAckermannDrive drive\n",
}


@pytest.fixture(scope="module")
def typestore():
    ts = rosbags_typesys.get_typestore(rosbags_typesys.Stores.ROS2_HUMBLE)
    types = {}
    for name, text in ACKERMANN_MSGS.items():
        types.update(rosbags_typesys.get_types_from_msg(text, name))
    ts.register(types)
    return ts


def ros_name(cls) -> str:
    """'sensor_msgs::msg::dds_::LaserScan_' -> 'sensor_msgs/msg/LaserScan' (the ROS 2 mapping)."""
    pkg, msg, dds, typ = cls.__idl_typename__.split("::")
    assert (msg, dds) == ("msg", "dds_") and typ.endswith("_")
    return f"{pkg}/msg/{typ[:-1]}"


def to_rosbags(ts, ours):
    """Rebuild `ours` as a rosbags message, walking rosbags' own field definitions."""
    name = ros_name(type(ours))
    _, fields = ts.fielddefs[name]
    values = {}
    for fname, (kind, spec) in fields:
        value = getattr(ours, fname)
        if kind.name == "NAME":
            values[fname] = to_rosbags(ts, value)
        elif kind.name == "BASE":
            values[fname] = value
        else:  # ARRAY or SEQUENCE of a base type
            (_, (dtype, _)), _ = spec
            values[fname] = np.array(value, dtype=dtype)
    return ts.types[name](**values)


def samples():
    rng = np.random.default_rng(7)
    stamp = m.Time(sec=1_700_000_123, nanosec=987_654_321)
    cov = rng.normal(size=36).tolist()
    pose = m.Pose(m.Point(1.5, -2.25, 0.125), m.Quaternion(0.0, 0.0, 0.38268343, 0.92387953))
    twist = m.Twist(m.Vector3(3.2, -0.1, 0.0), m.Vector3(0.0, 0.0, -1.75))
    scan = m.LaserScan(
        header=m.Header(stamp, "ego_racecar/laser"),
        angle_min=-2.35,
        angle_max=2.35,
        angle_increment=4.7 / 1079,
        time_increment=1e-5,
        scan_time=0.025,
        range_min=0.06,
        range_max=30.0,
        ranges=rng.uniform(0, 30, 1080).tolist(),
        intensities=rng.uniform(0, 1, 7).tolist(),
    )
    return [
        stamp,
        m.Header(stamp, "map"),
        m.Empty(),
        pose,
        twist,
        m.PoseWithCovarianceStamped(m.Header(stamp, "map"), m.PoseWithCovariance(pose, cov)),
        m.Odometry(
            m.Header(stamp, "map"),
            "ego_racecar/base_link",
            m.PoseWithCovariance(pose, cov),
            m.TwistWithCovariance(twist, cov[::-1]),
        ),
        scan,
        m.AckermannDrive(0.31, 0.5, 4.25, -1.0, 0.0),
        m.AckermannDriveStamped(m.Header(stamp, "ab"), m.AckermannDrive(speed=2.0)),
    ]


@pytest.mark.parametrize("msg", samples(), ids=lambda x: type(x).__name__)
def test_field_names_and_order_match_ros(typestore, msg):
    _, fields = typestore.fielddefs[ros_name(type(msg))]
    assert [f.name for f in dataclasses.fields(msg)] == [name for name, _ in fields]


@pytest.mark.parametrize("msg", samples(), ids=lambda x: type(x).__name__)
def test_bytes_equal_rosbags_cdr(typestore, msg):
    ours = msg.serialize()
    theirs = bytes(typestore.serialize_cdr(to_rosbags(typestore, msg), ros_name(type(msg))))
    assert ours[:4] == b"\x00\x01\x00\x00"  # encapsulation: plain CDR (XCDR1), little-endian
    assert ours == theirs
    # and rosbags' bytes read back into the same message
    assert type(msg).deserialize(theirs).serialize() == ours


def test_f1tenth_scan_is_4380_bytes_with_encapsulation_header(typestore):
    # 4 encapsulation + 8 stamp + 4 length + 6 "laser\0" + 2 pad + 7 x 4 floats
    # + 4 length + 1080 x 4 ranges + 4 length of empty intensities = 4380.
    scan = m.LaserScan(header=m.Header(frame_id="laser"), ranges=[1.0] * 1080)
    ours = scan.serialize()
    assert len(ours) == 4 + 8 + 4 + 6 + 2 + 7 * 4 + 4 + 1080 * 4 + 4 == 4380
    theirs = typestore.serialize_cdr(to_rosbags(typestore, scan), "sensor_msgs/msg/LaserScan")
    assert bytes(theirs) == ours
    # f1tenth_gym_ros's frame "ego_racecar/laser" (17 chars + NUL + 2 pad) makes it 4392.
    scan.header.frame_id = "ego_racecar/laser"
    assert len(scan.serialize()) == 4380 - (6 + 2) + (18 + 2) == 4392
