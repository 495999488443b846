"""The `ros` config node (conf/ros/default.yaml) as checked, typed settings."""

from __future__ import annotations

import os
from dataclasses import dataclass

from omegaconf import DictConfig

RELIABILITY = ("reliable", "best_effort")
DURABILITY = ("volatile", "transient_local")
TRANSPORTS = ("auto", "rclpy", "dds")
# f1tenth_gym_ros's two cars (ego_racecar, opp_racecar): the ego's topics and frames are
# ros.topics and ros.frames, another car's are ros.<car> over them.
CARS = ("ego", "opp")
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
    opp_odom: str  # the other car's odometry, as f1tenth_gym_ros publishes it for two cars
    initialpose: str
    reset: str


@dataclass(frozen=True)
class Frames:
    map: str
    base_link: str
    laser: str


@dataclass(frozen=True)
class RosSettings:
    car: str  # whose topics and frames these are (CARS)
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


def ros_settings(ros_cfg: DictConfig, car: str | None = None) -> RosSettings:
    """The settings of `car`'s node (default: ros.car's): its topics and frames, the rest shared."""
    car = str(ros_cfg.car) if car is None else car
    if car not in CARS:
        raise ValueError(f"ros.car must be one of {CARS}, got {car!r}")
    topics, frames = dict(ros_cfg.topics), dict(ros_cfg.frames)
    if car != CARS[0]:
        topics.update(ros_cfg[car].topics)
        frames.update(ros_cfg[car].frames)
    transport = str(ros_cfg.transport)
    if transport not in TRANSPORTS:
        raise ValueError(f"ros.transport must be one of {TRANSPORTS}, got {transport!r}")
    domain = ros_cfg.get("domain_id")
    sim_time = ros_cfg.use_sim_time
    if not isinstance(sim_time, bool):
        raise ValueError(f"ros.use_sim_time must be true or false, got {sim_time!r}")
    return RosSettings(
        car=car,
        transport=transport,
        domain_id=ros_domain_id(None if domain is None else int(domain)),
        use_sim_time=sim_time,
        topics=Topics(**{k: str(v) for k, v in topics.items()}),
        frames=Frames(**{k: str(v) for k, v in frames.items()}),
        publish=_qos(ros_cfg, "publish"),
        stream=_qos(ros_cfg, "stream"),
        event=_qos(ros_cfg, "event"),
    )
