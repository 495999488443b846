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
    b.fleet.close()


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
    state = bridge.fleet.state(0)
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
    state = bridge.fleet.state(0)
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
    poses = [bridge.fleet.state(0).pose]
    for _ in range(steps):
        bridge.step()
        poses.append(bridge.fleet.state(0).pose)
    bridge.fleet.close()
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
        b.fleet.close()
    clocks = [seconds(c.clock) for c in memory_transport.published["/clock"]]
    scans = [seconds(s.header.stamp) for s in memory_transport.published["/scan"]]
    assert clocks == scans and len(clocks) == 4  # the reset's scan, then one per step
    assert np.diff(clocks) == pytest.approx([b.fleet.control_dt] * 3, abs=1e-6)
    b2 = build_bridge(compose(OVERRIDES), type(memory_transport)())
    b2.fleet.close()
    assert "/clock" not in b2.transport.published  # off by default (f1tenth_gym_ros has none)


# -- two cars (ros.bridge.cars=2): f1tenth_gym_ros's ego and opponent ---------------------------

TWO_CARS = [*OVERRIDES, "ros.bridge.cars=2", "env.lidar.noise_std=0"]


def drive(transport, topic, steer, speed):
    m = transport.msgs
    msg = m.AckermannDriveStamped(drive=m.AckermannDrive(steering_angle=steer, speed=speed))
    transport.deliver(topic, msg)


def test_ros_car_opp_swaps_in_the_opponents_topics_and_frames(settings):
    from f1exp.ros.settings import ros_settings

    ros = compose(OVERRIDES).ros
    opp = ros_settings(ros, "opp")
    assert (opp.topics.scan, opp.topics.odom, opp.topics.drive) == (
        "/opp_scan", "/opp_racecar/odom", "/opp_drive"
    )  # fmt: skip
    assert (opp.frames.base_link, opp.frames.laser) == (
        "opp_racecar/base_link",
        "opp_racecar/laser",
    )
    assert opp.topics.initialpose == settings.topics.initialpose and opp.frames.map == "map"
    assert ros_settings(compose([*OVERRIDES, "ros.car=opp"]).ros) == opp
    assert ros_settings(ros) == settings and settings.car == "ego"  # the default: one car
    with pytest.raises(ValueError, match="ros.car"):
        ros_settings(ros, "third")


def test_two_cars_each_on_its_topics_see_each_other(memory_transport):
    from f1exp.sim.fleet import SoloFleet

    from .conftest import sees_other_car, walls_only

    cfg = compose(TWO_CARS)
    bridge = build_bridge(cfg, memory_transport)
    walls = walls_only(cfg)
    try:
        assert not isinstance(bridge.fleet, SoloFleet) and bridge.fleet.count == 2
        drive(memory_transport, "/drive", 0.0, 2.0)  # the ego straight on
        drive(memory_transport, "/opp_drive", 0.0, 1.0)  # the opponent behind it, slower
        for _ in range(25):  # 1 s
            bridge.step()
        published = memory_transport.published
        ego, opp = published["/ego_racecar/odom"][-1], published["/opp_racecar/odom"][-1]
        assert ego.twist.twist.linear.x == pytest.approx(2.0, abs=0.05)
        assert opp.twist.twist.linear.x == pytest.approx(1.0, abs=0.05)
        assert opp.child_frame_id == "opp_racecar/base_link"
        assert published["/opp_scan"][-1].header.frame_id == "opp_racecar/laser"
        assert len(published["/scan"]) == len(published["/opp_scan"]) == 26  # reset + 25 steps
        # The grid: the opponent 1.5 m behind the ego, across: it sees the ego, not vice versa.
        own, other = bridge.fleet.state(1).pose, bridge.fleet.state(0).pose
        lidar, body = bridge.lidar, instantiate_footprint(cfg)
        opp_scan = np.asarray(published["/opp_scan"][-1].ranges)
        assert sees_other_car(opp_scan, walls(own), lidar, body, own, other)
        ego_scan = np.asarray(published["/scan"][-1].ranges)
        assert not sees_other_car(ego_scan, walls(other), lidar, body, other, own)
        np.testing.assert_allclose(ego_scan, walls(other), atol=1e-5)  # walls alone
        summary = bridge.summary()
        assert summary["opp"]["progress"] > 0 and summary["progress"] > summary["opp"]["progress"]
    finally:
        bridge.fleet.close()


def test_initialpose_moves_the_ego_and_stops_the_opponent_where_it_is(memory_transport):
    from .conftest import sees_other_car, walls_only

    cfg = compose(TWO_CARS)
    bridge = build_bridge(cfg, memory_transport)
    try:
        drive(memory_transport, "/opp_drive", 0.0, 2.0)
        for _ in range(25):
            bridge.step()
        opp = bridge.fleet.state(1).pose
        m = memory_transport.msgs
        # The ego 2 m behind the opponent on the straight (facing +x): now it sees the opponent.
        behind = m.Pose(
            position=m.Point(x=opp[0] - 2.0, y=opp[1]), orientation=quaternion_msg(m, 0)
        )
        memory_transport.deliver(
            "/initialpose", m.PoseWithCovarianceStamped(pose=m.PoseWithCovariance(pose=behind))
        )
        bridge.step()
        ego_pose, opp_now = bridge.fleet.state(0).pose, bridge.fleet.state(1)
        assert np.allclose(opp_now.pose, opp, atol=1e-6) and abs(opp_now.speed) < 0.1
        assert bridge.cars[1].command == (0.0, 0.0)
        scan = np.asarray(memory_transport.published["/scan"][-1].ranges)
        body = instantiate_footprint(cfg)
        assert sees_other_car(scan, walls_only(cfg)(ego_pose), bridge.lidar, body, ego_pose, opp)
    finally:
        bridge.fleet.close()


def instantiate_footprint(cfg):
    from hydra.utils import instantiate

    return instantiate(cfg.vehicle).footprint


def test_each_cars_opp_odom_is_the_other_cars_odometry(memory_transport):
    bridge = build_bridge(compose(TWO_CARS), memory_transport)
    bridge.fleet.close()
    published = memory_transport.published
    assert published["/ego_racecar/opp_odom"] == published["/opp_racecar/odom"]
    assert published["/opp_racecar/opp_odom"] == published["/ego_racecar/odom"]
    one = build_bridge(compose(OVERRIDES), type(memory_transport)())
    one.fleet.close()
    assert "/ego_racecar/opp_odom" not in one.transport.published  # one car: no other


def test_sim_ros_refuses_to_drive_the_opponent():
    from f1exp.envs.factory import build_env

    with pytest.raises(ValueError, match="ros.car=ego"):
        build_env(compose([*OVERRIDES, "sim=ros", "ros.car=opp"]))


def test_bridge_serves_one_or_two_cars(memory_transport):
    with pytest.raises(ValueError, match="ros.bridge.cars"):
        build_bridge(compose([*OVERRIDES, "ros.bridge.cars=3"]), memory_transport)
