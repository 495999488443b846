"""Sensor models, the one LiDAR preprocessing shared by the env and the ROS 2 node, and the
observation contract every consumer of an observation uses."""

from f1exp.sensors.lidar import LidarSensor, preprocess_scan
from f1exp.sensors.observation import ObservationContract, ObservedScan

__all__ = ["LidarSensor", "ObservationContract", "ObservedScan", "preprocess_scan"]
