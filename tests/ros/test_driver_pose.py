"""The pose contract on the ROS node: a policy that reads the pose gets odometry's, and waits
(speed 0) until the first odometry; pure pursuit commands on the node what it commands in the
env for the same pose and scan."""

from __future__ import annotations

import math

import numpy as np
import pytest

from f1exp.agents.policy import Policy
from f1exp.envs.actions import ActionScaler
from f1exp.ros.convert import quaternion_msg
from f1exp.ros.driver import CommandLimits, DriverNode
from f1exp.ros.scan_matching import ScanMatcher
from f1exp.sensors.lidar import LidarSensor
from f1exp.sensors.observation import ObservationContract, ObservedScan

LIDAR = LidarSensor(beams=1080, fov=4.7, max_range=30.0, min_range=0.0, noise_std=0.0, offset=0.275)
ACTIONS = ActionScaler(steer_max=0.4189, v_min=0.5, v_max=5.0)
CONTRACT = ObservationContract(
    ObservedScan(beams=1080, fov=4.7, max_range=30.0, min_range=0.0, offset=0.275, downsample=10),
    speed_scale=5.0,
    steer_max=0.4189,
    v_min=0.5,
    v_max=5.0,
)


class PoseRecorder(Policy):
    uses_pose = True

    def __init__(self):
        self.seen = []

    def act(self, obs):
        self.seen.append(obs)
        return np.array([0.5, 1.0], np.float32)


def odom(t, x, y, yaw, speed):
    m = t.msgs
    pose = m.Pose(position=m.Point(x=x, y=y, z=0.0), orientation=quaternion_msg(m, yaw))
    return m.Odometry(
        pose=m.PoseWithCovariance(pose=pose),
        twist=m.TwistWithCovariance(twist=m.Twist(linear=m.Vector3(x=speed))),
    )


def scan(t, ranges):
    m = t.msgs
    return m.LaserScan(
        header=m.Header(stamp=m.Time(sec=1, nanosec=0), frame_id="laser"),
        angle_min=-2.35,
        angle_increment=4.7 / 1079,
        ranges=list(np.asarray(ranges, dtype=np.float64)),
    )


def drives(t):
    return [(d.drive.steering_angle, d.drive.speed) for d in t.published.get("/drive", [])]


def test_a_pose_policy_gets_odometry_and_waits_for_it(memory_transport, settings):
    t, policy = memory_transport, PoseRecorder()
    DriverNode(
        t,
        policy,
        settings,
        contract=CONTRACT,
        actions=ACTIONS,
        limits=CommandLimits(-0.4189, 0.4189, -5.0, 20.0),
        matcher=ScanMatcher(LIDAR.angles(), "resample", 0.005),
        watchdog_timeout=0.1,
    )
    t.deliver("/scan", scan(t, np.full(1080, 5.0)))
    assert policy.seen == [] and drives(t) == [(0.0, 0.0)]  # no pose yet: stand still
    t.deliver("/ego_racecar/odom", odom(t, 1.0, 2.0, 0.5, 1.5))
    t.deliver("/scan", scan(t, np.full(1080, 5.0)))
    np.testing.assert_allclose(policy.seen[-1]["pose"], [1.0, 2.0, 0.5], atol=1e-12)
    assert drives(t)[-1] == pytest.approx((0.5 * 0.4189, 5.0))
    t.deliver("/ego_racecar/odom", odom(t, 1.0, 2.0, float("nan"), 1.5))  # a bad pose is ignored
    t.deliver("/scan", scan(t, np.full(1080, 5.0)))
    np.testing.assert_allclose(policy.seen[-1]["pose"], [1.0, 2.0, 0.5], atol=1e-12)


def test_pure_pursuit_on_the_node_commands_what_it_commands_in_the_env(memory_transport):
    from f1exp.agents.build import build_policy
    from f1exp.agents.policy import with_pose
    from f1exp.config import compose
    from f1exp.ros.drive import build_driver
    from f1exp.sensors.observation import ObservationContract

    t = memory_transport
    cfg = compose(["agent=pure_pursuit", "track=oval"])
    node = build_driver(cfg, t)
    pose, speed = (3.0, -4.8, 0.1), 2.0  # near the bottom straight, a little off the line
    ranges = np.full(1080, 6.0)
    t.deliver("/ego_racecar/odom", odom(t, *pose, speed))
    t.deliver("/scan", scan(t, ranges))
    # The same policy in the env's way: observation and pose as f1exp-eval gives them.
    contract = ObservationContract.from_env(cfg.env)
    direct = build_policy(cfg, contract.observation_space())
    obs = contract.observe(ranges, speed, 0.0, np.zeros(2, np.float32))
    want = direct.actions.to_command(direct.act(with_pose(direct, obs, pose)))
    assert drives(t)[-1] == pytest.approx(want, abs=1e-6)
    assert math.isfinite(drives(t)[-1][0]) and drives(t)[-1][1] > 0
    assert node.scans == 1
