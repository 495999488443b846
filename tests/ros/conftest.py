"""Shared pieces of the ROS tests: an in-memory transport and loopback DDS environments."""

from __future__ import annotations

import os
import random
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

from f1exp.ros.loopback import loopback_env
from f1exp.ros.settings import QosProfile, ros_settings
from f1exp.ros.transport import Transport

REPO = Path(__file__).resolve().parents[2]
# What f1tenth_gym_ros asks of every publisher and subscription it makes (a plain depth of 10
# in rclpy: reliable, volatile, keep last 10); the ROS-side peers of the tests use it too.
GYM_ROS_QOS = QosProfile("reliable", 10, "volatile")


class MemoryTransport(Transport):
    """Delivers published messages to the subscribers of the same topic, in process."""

    def __init__(self) -> None:
        from f1exp.ros import dds_msgs

        self.msgs = dds_msgs
        self.domain_id = 0
        self.subscribers: dict[str, list] = {}
        self.published: dict[str, list] = {}
        self.wall = 1_700_000_000.0

    def publisher(self, topic, msg_type, qos):
        def publish(msg):
            assert isinstance(msg, msg_type)
            self.published.setdefault(topic, []).append(msg)
            for callback in self.subscribers.get(topic, []):
                callback(msg)

        return publish

    def subscribe(self, topic, msg_type, callback, qos):
        self.subscribers.setdefault(topic, []).append(callback)

    def deliver(self, topic, msg):
        for callback in self.subscribers[topic]:
            callback(msg)

    def spin_once(self, timeout):
        pass

    def now(self):
        return self.wall


@pytest.fixture
def memory_transport():
    pytest.importorskip("cyclonedds")
    return MemoryTransport()


@pytest.fixture(scope="session")
def settings():
    return ros_settings(OmegaConf.load(REPO / "conf" / "ros" / "default.yaml"))


def rclpy_ready() -> str | None:
    """Why the rclpy transport cannot run here (None: it can, ackermann_msgs built or found)."""
    import importlib.util

    if importlib.util.find_spec("rclpy") is None:
        return "rclpy is not installed: uv sync --inexact --group ros"
    from f1exp.ros import rosidl_build

    try:
        import ackermann_msgs.msg  # noqa: F401 - a sourced ROS with the package
    except ImportError:
        if not rosidl_build.ros_prefixes():
            return "no rosidl generators to build ackermann_msgs: uv sync --inexact --group ros"
        missing = rosidl_build.missing_tools()
        if missing:
            return f"building ackermann_msgs for rclpy needs {', '.join(missing)}"
        rosidl_build.built_package()  # a failing build is a failure, not a skip
    return None


@pytest.fixture(scope="session")
def loopback_files(tmp_path_factory):
    return loopback_env(tmp_path_factory.mktemp("loopback"))


def own_domain_id() -> int:
    """A random DDS domain in 1..200 that no other pytest-xdist worker can draw, the next one up
    included (the isolation test listens there): worker k of n draws from the domains
    2k + 1 + 2n * i, so DDS tests running side by side never meet."""
    worker = int(os.environ.get("PYTEST_XDIST_WORKER", "gw0").removeprefix("gw"))
    workers = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
    return random.SystemRandom().choice(range(1 + 2 * worker, 200, 2 * workers))


@pytest.fixture
def dds_env(monkeypatch, loopback_files):
    """A DDS test's environment: loopback only (both vendors), a domain of its own."""
    pytest.importorskip("cyclonedds")
    env = dict(os.environ)
    env.update(
        loopback_files,
        ROS_DOMAIN_ID=str(own_domain_id()),
        F1EXP_ROOT=str(REPO),
        OMP_NUM_THREADS="1",
        PYTHONUNBUFFERED="1",
    )
    for key in (*loopback_files, "ROS_DOMAIN_ID"):
        monkeypatch.setenv(key, env[key])
    return env


@pytest.fixture(scope="session")
def rclpy_transport_ready():
    reason = rclpy_ready()
    if reason:
        pytest.skip(reason)


# The middleware of each end of a test's conversation: the node under test, the test's peer.
# "rclpy" is the real ROS 2 stack (rclpy on Fast DDS), "dds" f1exp's Cyclone DDS transport; a
# pair of both is what a car running ROS 2 and a laptop without it make.
PAIRS = {
    "dds": ("dds", "dds"),
    "rclpy": ("rclpy", "rclpy"),
    "cross_vendor": ("dds", "rclpy"),
}


@pytest.fixture(params=list(PAIRS))
def pair(request):
    """(node transport, peer transport); skips a pair needing rclpy where it cannot run."""
    node, peer = PAIRS[request.param]
    if "rclpy" in (node, peer):
        request.getfixturevalue("rclpy_transport_ready")
    return node, peer


class Peer:
    """The test's end of a ROS conversation: publishes scans/odom, records /drive with times."""

    def __init__(self, kind: str, settings) -> None:
        import time

        from f1exp.ros.settings import ros_domain_id
        from f1exp.ros.transport import make_transport

        self.time = time
        self.transport = t = make_transport(kind, "f1exp_test_peer", ros_domain_id())
        m = self.msgs = t.msgs
        # f1tenth_gym_ros's QoS on the ROS side; the DDS peer listens reliably with a deep
        # history so that no command goes unseen.
        publish = GYM_ROS_QOS if kind == "rclpy" else settings.publish
        listen = GYM_ROS_QOS if kind == "rclpy" else QosProfile("reliable", 1000, "volatile")
        self.publish_scan = t.publisher("/scan", m.LaserScan, publish)
        self.publish_odom = t.publisher("/ego_racecar/odom", m.Odometry, publish)
        self.publish_reset = t.publisher("/f1exp/reset", m.Empty, settings.event)
        self.publish_clock = t.publisher("/clock", m.Clock, publish)
        self.drives: list[tuple[float, object]] = []
        t.subscribe("/drive", m.AckermannDriveStamped, self._on_drive, listen)

    def _on_drive(self, msg) -> None:
        self.drives.append((self.time.monotonic(), msg))

    def spin_for(self, seconds: float) -> None:
        end = self.time.monotonic() + seconds
        while (left := end - self.time.monotonic()) > 0:
            self.transport.spin_once(left)

    def wait_for(self, predicate, timeout: float, what: str) -> None:
        end = self.time.monotonic() + timeout
        while not predicate():
            left = end - self.time.monotonic()
            if left <= 0:
                raise AssertionError(f"timed out after {timeout} s waiting for {what}")
            self.transport.spin_once(min(left, 0.05))

    def scan(self, ranges, angle_min=-2.35, increment=4.7 / 1079, stamp=0.0):
        from f1exp.ros.convert import time_msg

        m = self.msgs
        return m.LaserScan(
            header=m.Header(stamp=time_msg(m, stamp), frame_id="ego_racecar/laser"),
            angle_min=angle_min,
            angle_max=-angle_min,
            angle_increment=increment,
            range_max=30.0,
            ranges=[float(r) for r in ranges],
        )

    def odom(self, speed: float, stamp=0.0):
        from f1exp.ros.convert import time_msg

        m = self.msgs
        twist = m.TwistWithCovariance(twist=m.Twist(linear=m.Vector3(x=float(speed))))
        return m.Odometry(
            header=m.Header(stamp=time_msg(m, stamp), frame_id="map"),
            child_frame_id="ego_racecar/base_link",
            twist=twist,
        )

    def close(self) -> None:
        self.transport.close()


@pytest.fixture
def dds_peer(dds_env, settings):
    peer = Peer("dds", settings)
    yield peer
    peer.close()


@pytest.fixture
def peer(pair, dds_env, settings):
    """The test's peer on the pair's peer transport."""
    p = Peer(pair[1], settings)
    yield p
    p.close()


# m: the walls must stand this much beyond the other car's body centre for it to be in sight,
# and a reading may be this far off (LiDAR noise, beam spacing)
SIGHT_MARGIN = 0.1


def walls_only(cfg):
    """pose -> the exact scan an f1exp LiDAR takes there on the empty track (one car alone)."""
    from hydra.utils import instantiate

    from f1exp.envs.factory import build_lidar, build_track

    lidar, track = build_lidar(cfg.env), build_track(cfg.track)
    backend = instantiate(cfg.sim)(track=track, vehicle=instantiate(cfg.vehicle), lidar=lidar)

    def scan(pose):
        backend.reset(np.asarray(pose, dtype=np.float64))
        return backend.scan()

    return scan


def sees_other_car(ranges, walls, lidar, footprint, own, other) -> bool:
    """Whether the other car's body (base_link pose `other`) is in sight of the LiDAR of the car
    at `own`, and if so assert `ranges` shows it: the beam toward its body's centre reads its
    distance (within half the body's diagonal before the centre), not the walls'."""
    import math

    x, y, yaw = own
    laser = np.array([x, y]) + lidar.offset * np.array([math.cos(yaw), math.sin(yaw)])
    ox, oy, oyaw = other
    centre = np.array([ox, oy]) + footprint.center_offset * np.array(
        [math.cos(oyaw), math.sin(oyaw)]
    )
    dx, dy = centre - laser
    bearing = (math.atan2(dy, dx) - yaw + math.pi) % (2 * math.pi) - math.pi
    if abs(bearing) > 0.5 * lidar.fov:
        return False
    beam = int(np.argmin(np.abs(lidar.angles() - bearing)))
    distance = math.hypot(dx, dy)
    if walls[beam] < distance + SIGHT_MARGIN:
        return False  # a wall stands between them
    near = distance - 0.5 * math.hypot(footprint.length, footprint.width) - SIGHT_MARGIN
    assert near <= ranges[beam] <= distance + SIGHT_MARGIN, (ranges[beam], distance, walls[beam])
    return True
