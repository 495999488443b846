"""ROS 2 over Eclipse Cyclone DDS, without a ROS installation.

ROS 2 names the DDS topic of `/scan` "rt/scan" and the type of sensor_msgs/msg/LaserScan
"sensor_msgs::msg::dds_::LaserScan_" (see dds_msgs.py), and samples are XCDR1. Participants join
domain `ROS_DOMAIN_ID` like rclpy; CYCLONEDDS_URI configures Cyclone (network interface, ...).
Callbacks run in `spin_once`, on the caller's thread, from one wait set over all readers.
With `use_sim_time`, `now()` is the newest /clock message's time (0 before the first), as in ROS.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from cyclonedds.core import (
    InstanceState,
    Policy,
    Qos,
    ReadCondition,
    SampleState,
    ViewState,
    WaitSet,
)
from cyclonedds.domain import DomainParticipant
from cyclonedds.internal import InvalidSample
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

from f1exp.ros import dds_msgs
from f1exp.ros.convert import seconds
from f1exp.ros.settings import QosProfile
from f1exp.ros.transport import CLOCK_QOS, CLOCK_TOPIC, Transport

# ROS 2 prefix of topic names on DDS ("rt" = ROS topic).
TOPIC_PREFIX = "rt/"
# How long a reliable write may block on a full history before failing (rmw_cyclonedds: 100 ms).
MAX_BLOCKING_S = 0.1


def dds_topic_name(ros_topic: str) -> str:
    """'/scan' -> 'rt/scan'; a relative name resolves against the root namespace."""
    if not ros_topic or ros_topic.endswith("/") or "//" in ros_topic:
        raise ValueError(f"not a valid ROS topic name: {ros_topic!r}")
    return TOPIC_PREFIX + ros_topic.lstrip("/")


def dds_qos(qos: QosProfile) -> Qos:
    reliability = (
        Policy.Reliability.Reliable(max_blocking_time=duration(seconds=MAX_BLOCKING_S))
        if qos.reliability == "reliable"
        else Policy.Reliability.BestEffort
    )
    durability = (
        Policy.Durability.TransientLocal
        if qos.durability == "transient_local"
        else Policy.Durability.Volatile
    )
    return Qos(
        reliability,
        durability,
        Policy.History.KeepLast(qos.depth),
        # ROS 2 Humble readers only accept XCDR1 ("CDR v0") samples.
        Policy.DataRepresentation(use_cdrv0_representation=True),
    )


class DdsTransport(Transport):
    msgs = dds_msgs

    def __init__(self, domain_id: int, use_sim_time: bool = False) -> None:
        self.domain_id = domain_id
        self._participant = DomainParticipant(domain_id)
        self._waitset = WaitSet(self._participant)
        self._topics: dict[str, Topic] = {}
        self._readers: list[tuple[DataReader, ReadCondition, Callable[[Any], None], int]] = []
        self._keep: list[Any] = []  # writers, so they live as long as the transport
        self._sim_time: float | None = None
        if use_sim_time:
            self._sim_time = 0.0
            self.subscribe(CLOCK_TOPIC, dds_msgs.Clock, self._on_clock, CLOCK_QOS)

    def _on_clock(self, msg) -> None:
        self._sim_time = seconds(msg.clock)

    def now(self) -> float:
        return super().now() if self._sim_time is None else self._sim_time

    def _topic(self, ros_topic: str, msg_type: type) -> Topic:
        name = dds_topic_name(ros_topic)
        topic = self._topics.get(name)
        if topic is None:
            topic = self._topics[name] = Topic(self._participant, name, msg_type)
        elif topic.data_type is not msg_type:
            raise ValueError(f"topic {ros_topic} already has type {topic.data_type.__name__}")
        return topic

    def publisher(self, topic: str, msg_type: type, qos: QosProfile) -> Callable[[Any], None]:
        writer = DataWriter(self._participant, self._topic(topic, msg_type), qos=dds_qos(qos))
        self._keep.append(writer)
        return writer.write

    def subscribe(
        self, topic: str, msg_type: type, callback: Callable[[Any], None], qos: QosProfile
    ) -> None:
        reader = DataReader(self._participant, self._topic(topic, msg_type), qos=dds_qos(qos))
        condition = ReadCondition(reader, SampleState.Any | ViewState.Any | InstanceState.Any)
        self._waitset.attach(condition)
        self._readers.append((reader, condition, callback, qos.depth))

    def spin_once(self, timeout: float) -> None:
        if self._waitset.wait(duration(seconds=timeout)) == 0:
            return
        for reader, condition, callback, depth in self._readers:
            for sample in reader.take(N=depth, condition=condition):
                # Invalid samples only announce a writer leaving; they carry no data.
                if not isinstance(sample, InvalidSample):
                    callback(sample)

    def close(self) -> None:
        for _, condition, _, _ in self._readers:
            self._waitset.detach(condition)
        self._readers.clear()
        self._keep.clear()
        self._topics.clear()
        self._participant = None
