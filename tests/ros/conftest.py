"""Shared pieces of the ROS tests: an in-memory transport and loopback DDS environments."""

from __future__ import annotations

import os
import random
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from f1exp.ros.settings import ros_settings
from f1exp.ros.transport import Transport

REPO = Path(__file__).resolve().parents[2]
# Cyclone DDS restricted to the loopback interface, so tests never leave the machine.
LOOPBACK_URI = (
    "<CycloneDDS><Domain><General><Interfaces>"
    '<NetworkInterface address="127.0.0.1" multicast="true"/>'
    "</Interfaces></General></Domain></CycloneDDS>"
)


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


@pytest.fixture
def dds_env(monkeypatch):
    """Environment for a DDS test: loopback only, and a domain of its own against cross-talk."""
    pytest.importorskip("cyclonedds")
    env = dict(os.environ)
    env.update(
        CYCLONEDDS_URI=LOOPBACK_URI,
        ROS_DOMAIN_ID=str(random.SystemRandom().randint(1, 200)),
        F1EXP_ROOT=str(REPO),
        OMP_NUM_THREADS="1",
        PYTHONUNBUFFERED="1",
    )
    env.pop("ROS_DISTRO", None)  # the DDS transport, even where ROS 2 happens to be sourced
    for key in ("CYCLONEDDS_URI", "ROS_DOMAIN_ID"):
        monkeypatch.setenv(key, env[key])
    monkeypatch.delenv("ROS_DISTRO", raising=False)
    return env


class DdsPeer:
    """The test's end of a DDS conversation: publishes scans/odom, records /drive with times."""

    def __init__(self, settings) -> None:
        import time

        from f1exp.ros.dds_transport import DdsTransport
        from f1exp.ros.settings import QosProfile, ros_domain_id

        self.time = time
        self.transport = t = DdsTransport(ros_domain_id())
        m = self.msgs = t.msgs
        # The peer listens reliably with a deep history so that no command goes unseen.
        keep_all = QosProfile("reliable", 1000, "volatile")
        self.publish_scan = t.publisher("/scan", m.LaserScan, settings.publish)
        self.publish_odom = t.publisher("/ego_racecar/odom", m.Odometry, settings.publish)
        self.publish_reset = t.publisher("/f1exp/reset", m.Empty, settings.event)
        self.drives: list[tuple[float, object]] = []
        t.subscribe("/drive", m.AckermannDriveStamped, self._on_drive, keep_all)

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

    def close(self) -> None:
        self.transport.close()


@pytest.fixture
def dds_peer(dds_env, settings):
    peer = DdsPeer(settings)
    yield peer
    peer.close()
