"""SimBridge in process (memory transport): message conventions, commands, resets, parity."""

from __future__ import annotations

import math

import numpy as np
import pytest

from f1exp.config import compose
from f1exp.ros.bridge import build_bridge
from f1exp.ros.convert import quaternion_msg, yaw_of
from f1exp.ros.drive import build_driver

OVERRIDES = ["track=oval", "sim=single_track", "agent=ftg"]


@pytest.fixture
def cfg():
    return compose(OVERRIDES)


@pytest.fixture
def bridge(cfg, memory_transport):
    b = build_bridge(cfg, memory_transport)
    yield b
    b.backend.close()


def test_scan_and_odometry_follow_f1tenth_gym_ros(bridge, memory_transport, cfg):
    bridge.step()
    scan = memory_transport.published["/scan"][-1]
    odom = memory_transport.published["/ego_racecar/odom"][-1]
    lidar = cfg.env.lidar
    assert scan.header.frame_id == "ego_racecar/laser" and len(scan.ranges) == lidar.beams
    assert scan.angle_min == pytest.approx(-lidar.fov / 2) and scan.angle_max == -scan.angle_min
    # the last beam sits at angle_max: (beams - 1) increments from angle_min
    assert scan.angle_min + (lidar.beams - 1) * scan.angle_increment == pytest.approx(
        scan.angle_max
    )
    assert scan.range_max == lidar.max_range
    assert (odom.header.frame_id, odom.child_frame_id) == ("map", "ego_racecar/base_link")
    state = bridge.backend.state
    p = odom.pose.pose
    assert (p.position.x, p.position.y) == pytest.approx((state.x, state.y))
    assert yaw_of(p.orientation) == pytest.approx(state.yaw)
    # on the oval's start, at rest: s = 0 is the middle of the bottom straight, facing +x
    assert (state.x, state.y, state.yaw) == pytest.approx((0.0, -5.0, 0.0), abs=1e-6)
    # the straight's wall is 1.1 m to the right of the car: the beam at -pi/2 sees it
    # (the laser sits on the centre line, so it is 1.1 m away whatever the offset)
    angles = scan.angle_min + scan.angle_increment * np.arange(len(scan.ranges))
    right = int(np.argmin(np.abs(angles + math.pi / 2)))
    assert scan.ranges[right] == pytest.approx(1.1, abs=0.05)


def test_drive_commands_move_the_car_and_bad_ones_are_ignored(bridge, memory_transport):
    m = memory_transport.msgs
    memory_transport.deliver(
        "/drive", m.AckermannDriveStamped(drive=m.AckermannDrive(steering_angle=0.0, speed=2.0))
    )
    memory_transport.deliver(
        "/drive", m.AckermannDriveStamped(drive=m.AckermannDrive(steering_angle=math.nan))
    )
    for _ in range(50):  # 2 s
        bridge.step()
    odom = memory_transport.published["/ego_racecar/odom"][-1]
    assert odom.twist.twist.linear.x == pytest.approx(2.0, abs=0.05)
    assert odom.pose.pose.position.y == pytest.approx(-5.0, abs=0.01)  # straight ahead


def test_initialpose_resets_the_car_at_rest(bridge, memory_transport):
    m = memory_transport.msgs
    memory_transport.deliver("/drive", m.AckermannDriveStamped(drive=m.AckermannDrive(speed=3.0)))
    for _ in range(10):
        bridge.step()
    pose = m.Pose(position=m.Point(x=5.0, y=-4.5), orientation=quaternion_msg(m, 0.3))
    memory_transport.deliver(
        "/initialpose",
        m.PoseWithCovarianceStamped(pose=m.PoseWithCovariance(pose=pose)),
    )
    bridge.step()
    state = bridge.backend.state
    assert math.hypot(state.x - 5.0, state.y + 4.5) < 0.01 and abs(state.speed) < 0.1
    assert state.yaw == pytest.approx(0.3, abs=0.01)
    assert bridge.command == (0.0, 0.0)  # the old command does not carry over


def test_node_over_the_bridge_drives_exactly_like_the_policy_in_the_env(cfg, memory_transport):
    """Same seed, same backend: scan -> node -> /drive -> bridge retraces the env's rollout."""
    from f1exp.agents.build import build_policy
    from f1exp.envs.factory import build_env

    steps = 100
    env = build_env(cfg)
    policy = build_policy(cfg, env.observation_space)
    obs, info = env.reset(seed=int(cfg.seed))
    expected = [info["pose"]]
    for _ in range(steps):
        obs, _, terminated, truncated, info = env.step(policy.act(obs))
        expected.append(info["pose"])
        assert not (terminated or truncated)
    env.close()

    build_driver(cfg, memory_transport)  # subscribed before the bridge publishes its first scan
    bridge = build_bridge(cfg, memory_transport)
    poses = [bridge.backend.state.pose]
    for _ in range(steps):
        bridge.step()
        poses.append(bridge.backend.state.pose)
    bridge.backend.close()
    np.testing.assert_allclose(np.array(poses), np.array(expected), rtol=0, atol=1e-9)
    assert np.ptp(np.array(poses)[:, 0]) > 5.0  # and the car did go somewhere


def test_bridge_publishes_clock_with_the_scan_stamps_when_asked(memory_transport):
    from f1exp.ros.convert import seconds

    cfg = compose([*OVERRIDES, "ros.bridge.clock=true"])
    b = build_bridge(cfg, memory_transport)
    try:
        for _ in range(3):
            b.step()
    finally:
        b.backend.close()
    clocks = [seconds(c.clock) for c in memory_transport.published["/clock"]]
    scans = [seconds(s.header.stamp) for s in memory_transport.published["/scan"]]
    assert clocks == scans and len(clocks) == 4  # the reset's scan, then one per step
    assert np.diff(clocks) == pytest.approx([b.backend.control_dt] * 3, abs=1e-6)
    b2 = build_bridge(compose(OVERRIDES), type(memory_transport)())
    b2.backend.close()
    assert "/clock" not in b2.transport.published  # off by default (f1tenth_gym_ros has none)
