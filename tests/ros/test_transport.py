"""Transport choice, ROS_DOMAIN_ID, topic names, lazy imports, and DDS delivery and isolation."""

from __future__ import annotations

import os
import subprocess
import sys
import time

import pytest

from f1exp.ros.settings import QosProfile, ros_domain_id
from f1exp.ros.transport import make_transport

RELIABLE = QosProfile("reliable", 10, "volatile")
BEST_EFFORT = QosProfile("best_effort", 1, "volatile")


def test_node_modules_import_neither_middleware():
    code = (
        "import sys, f1exp.ros.drive, f1exp.ros.bridge, f1exp.ros.sim_backend\n"
        "bad = [m for m in sys.modules if m.split('.')[0] in ('cyclonedds', 'rclpy')]\n"
        "assert not bad, bad\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_domain_id_follows_ros_domain_id(monkeypatch):
    monkeypatch.delenv("ROS_DOMAIN_ID", raising=False)
    assert ros_domain_id() == 0  # ROS 2's default
    monkeypatch.setenv("ROS_DOMAIN_ID", "")
    assert ros_domain_id() == 0
    monkeypatch.setenv("ROS_DOMAIN_ID", "42")
    assert ros_domain_id() == 42
    assert ros_domain_id(7) == 7  # ros.domain_id wins
    monkeypatch.setenv("ROS_DOMAIN_ID", "car")
    with pytest.raises(ValueError, match="ROS_DOMAIN_ID"):
        ros_domain_id()
    with pytest.raises(ValueError, match="ros.domain_id"):
        ros_domain_id(300)


def test_ros_topic_names_map_onto_dds_topics():
    pytest.importorskip("cyclonedds")
    from f1exp.ros.dds_transport import dds_topic_name

    assert dds_topic_name("/scan") == "rt/scan"
    assert dds_topic_name("/ego_racecar/odom") == "rt/ego_racecar/odom"
    assert dds_topic_name("drive") == "rt/drive"
    for bad in ("", "/scan/", "//scan"):
        with pytest.raises(ValueError, match="topic"):
            dds_topic_name(bad)


def test_auto_picks_rclpy_where_it_imports_else_dds(dds_env):
    import importlib.util

    t = make_transport("auto", "test", ros_domain_id())
    try:
        assert t.domain_id == int(os.environ["ROS_DOMAIN_ID"])
        if importlib.util.find_spec("rclpy") is not None:
            assert type(t).__name__ == "RclpyTransport"
            assert t.msgs.AckermannDriveStamped.__module__.startswith("ackermann_msgs.msg")
        else:
            assert type(t).__name__ == "DdsTransport"
            with pytest.raises(RuntimeError, match="group ros"):
                make_transport("rclpy", "test", 0)
    finally:
        t.close()


def test_built_ackermann_msgs_serialise_like_the_dds_types(rclpy_transport_ready):
    """rclpy's ackermann_msgs (built from its .msg files) and its other messages write the same
    CDR bytes as the Cyclone DDS types (themselves checked against rosbags in
    test_cdr_parity.py): the same layout on the wire."""
    from rclpy.serialization import deserialize_message, serialize_message

    from f1exp.ros import dds_msgs
    from f1exp.ros.rclpy_transport import RclpyTransport

    def drive(m):
        header = m.Header(stamp=m.Time(sec=3, nanosec=7), frame_id="ego_racecar/base_link")
        command = m.AckermannDrive(steering_angle=0.25, speed=1.5, acceleration=0.5, jerk=-2.0)
        return m.AckermannDriveStamped(header=header, drive=command)

    def clock(m):
        return m.Clock(clock=m.Time(sec=12, nanosec=345))

    r = RclpyTransport.msgs
    for build in (drive, clock):
        wire = serialize_message(build(r))
        ours = build(dds_msgs).serialize(use_version_2=False)
        # CDR leaves alignment padding undefined and rclpy's Fast CDR does not clear it (the 2
        # bytes after the frame id hold whatever was in memory): the same length, and each side
        # reads the other's bytes as the message sent.
        assert len(wire) == len(ours)
        assert deserialize_message(ours, type(build(r))) == build(r)
        assert type(build(dds_msgs)).deserialize(wire) == build(dds_msgs)
        assert deserialize_message(wire, type(build(r))) == build(r)


def test_dds_delivers_within_a_domain_and_not_across(dds_env):
    from f1exp.ros.dds_transport import DdsTransport

    domain = int(os.environ["ROS_DOMAIN_ID"])
    sender, same, other = DdsTransport(domain), DdsTransport(domain), DdsTransport(domain + 1)
    m = sender.msgs
    publish = sender.publisher("/chatter", m.AckermannDriveStamped, RELIABLE)
    heard, overheard = [], []
    same.subscribe("/chatter", m.AckermannDriveStamped, heard.append, BEST_EFFORT)
    other.subscribe("/chatter", m.AckermannDriveStamped, overheard.append, BEST_EFFORT)
    end = time.monotonic() + 10.0
    while not heard and time.monotonic() < end:
        publish(m.AckermannDriveStamped(drive=m.AckermannDrive(speed=1.25)))
        same.spin_once(0.05)
        other.spin_once(0.0)
    for _ in range(10):
        other.spin_once(0.02)
    assert heard and heard[0].drive.speed == 1.25
    assert overheard == []
    for t in (sender, same, other):
        t.close()
