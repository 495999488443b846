"""Sensor models and the one LiDAR preprocessing shared by the env and the ROS 2 node."""

from f1exp.sensors.lidar import LidarSensor, preprocess_scan

__all__ = ["LidarSensor", "preprocess_scan"]
