"""The `ros` config node (conf/ros/default.yaml) as checked, typed settings."""

from __future__ import annotations

import os
from dataclasses import dataclass

from omegaconf import DictConfig

RELIABILITY = ("reliable", "best_effort")
DURABILITY = ("volatile", "transient_local")
TRANSPORTS = ("auto", "rclpy", "dds")
# ROS 2 (REP 2005 / DDS port mapping) accepts domain ids 0..232 on Linux.
MAX_DOMAIN_ID = 232


@dataclass(frozen=True)
class QosProfile:
    """The subset of ROS 2 QoS the f1exp nodes use: history is always keep-last `depth`."""

    reliability: str
    depth: int
    durability: str

    def __post_init__(self) -> None:
        if self.reliability not in RELIABILITY:
            raise ValueError(f"ros.qos.*.reliability must be one of {RELIABILITY}")
        if self.durability not in DURABILITY:
            raise ValueError(f"ros.qos.*.durability must be one of {DURABILITY}")
        if self.depth < 1:
            raise ValueError(f"ros.qos.*.depth must be >= 1, got {self.depth}")


@dataclass(frozen=True)
class Topics:
    scan: str
    odom: str
    drive: str
    initialpose: str
    reset: str


@dataclass(frozen=True)
class Frames:
    map: str
    base_link: str
    laser: str


@dataclass(frozen=True)
class RosSettings:
    transport: str
    domain_id: int
    use_sim_time: bool  # stamps from /clock, as ROS 2's parameter of that name
    topics: Topics
    frames: Frames
    # publish: every publisher; stream: subscriptions to periodic data (scan, odom, drive),
    # newest sample wins; event: subscriptions to one-off requests (reset, initialpose).
    publish: QosProfile
    stream: QosProfile
    event: QosProfile


def ros_domain_id(value: int | None = None) -> int:
    """The DDS domain: `value` if given, else ROS_DOMAIN_ID as ROS 2 reads it (unset/empty: 0)."""
    source = "ros.domain_id"
    if value is None:
        source = "ROS_DOMAIN_ID"
        raw = os.environ.get("ROS_DOMAIN_ID", "").strip()
        try:
            value = int(raw) if raw else 0
        except ValueError:
            raise ValueError(f"ROS_DOMAIN_ID must be an integer, got {raw!r}") from None
    if not 0 <= int(value) <= MAX_DOMAIN_ID:
        raise ValueError(f"{source} must be in [0, {MAX_DOMAIN_ID}], got {value}")
    return int(value)


def _qos(cfg: DictConfig, name: str) -> QosProfile:
    c = cfg.qos[name]
    return QosProfile(str(c.reliability), int(c.depth), str(c.durability))


def ros_settings(ros_cfg: DictConfig) -> RosSettings:
    transport = str(ros_cfg.transport)
    if transport not in TRANSPORTS:
        raise ValueError(f"ros.transport must be one of {TRANSPORTS}, got {transport!r}")
    domain = ros_cfg.get("domain_id")
    sim_time = ros_cfg.use_sim_time
    if not isinstance(sim_time, bool):
        raise ValueError(f"ros.use_sim_time must be true or false, got {sim_time!r}")
    return RosSettings(
        transport=transport,
        domain_id=ros_domain_id(None if domain is None else int(domain)),
        use_sim_time=sim_time,
        topics=Topics(**{k: str(v) for k, v in ros_cfg.topics.items()}),
        frames=Frames(**{k: str(v) for k, v in ros_cfg.frames.items()}),
        publish=_qos(ros_cfg, "publish"),
        stream=_qos(ros_cfg, "stream"),
        event=_qos(ros_cfg, "event"),
    )
