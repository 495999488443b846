"""The interface every simulation backend implements."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np


@dataclass
class CarState:
    """The car's state as the env needs it. Pose is of base_link (rear-axle centre), world frame."""

    x: float
    y: float
    yaw: float
    speed: float  # m/s, signed along the heading
    steer: float  # front-wheel steering angle, rad
    yaw_rate: float  # rad/s

    @property
    def pose(self) -> np.ndarray:
        return np.array([self.x, self.y, self.yaw])


class SimBackend(ABC):
    """A simulator of one car on one track (several cars: f1exp.sim.fleet.Fleet).

    `step` advances one control period (`control_dt` seconds) holding the commanded target
    steering angle (rad) and target speed (m/s); the backend's low-level controllers (steering
    rate limit, speed controller) turn them into actuation. `scan` returns exact ray-cast ranges
    in metres for the LiDAR's beams (the env's LidarSensor adds noise and clipping).
    """

    control_dt: float

    @abstractmethod
    def reset(self, pose: np.ndarray, speed: float = 0.0) -> CarState:
        """Place base_link exactly at pose [x, y, yaw], at rest unless `speed` is given."""

    @abstractmethod
    def step(self, steer: float, speed: float) -> CarState:
        """Advance one control period with these targets; return the new state."""

    @abstractmethod
    def scan(self) -> np.ndarray:
        """Exact distances (m) along every LiDAR beam from the sensor, capped at max range."""

    @property
    @abstractmethod
    def state(self) -> CarState:
        """The current state."""

    @property
    @abstractmethod
    def collision(self) -> bool:
        """Whether the car's body touches a wall now (or touched one during the last step)."""

    def set_vehicle(self, vehicle) -> None:
        """Drive from now on a car with these VehicleParams (domain randomisation, applied
        before a reset): friction, mass, acceleration and top-speed limits, steering angle and
        rate limits. The low-level controllers keep their tuning; the body is not resized.
        A backend whose physics are not ours (a remote simulator) refuses."""
        raise ValueError(
            f"{type(self).__name__} cannot change the car's physics per episode: use "
            "randomize=none, or randomise only lidar_* and latency_steps"
        )

    def close(self) -> None:  # noqa: B027 - backends without resources need not override it
        """Release resources (viewers, processes, sockets)."""
