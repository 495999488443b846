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
