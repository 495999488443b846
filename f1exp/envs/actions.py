"""The normalised action space shared by the env, every policy and the ROS 2 node.

An action is (steering, speed) in [-1, 1]^2: steering = a0 * steer_max (symmetric limits) and the
target speed maps a1 linearly from [-1, 1] onto [v_min, v_max]: the contract every driver, the
replay and the ROS node rely on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ActionScaler:
    steer_max: float  # rad, symmetric steering limit
    v_min: float  # m/s, target speed at a1 = -1
    v_max: float  # m/s, target speed at a1 = +1

    def __post_init__(self) -> None:
        if self.steer_max <= 0:
            raise ValueError(f"env.action.steer_max must be > 0, got {self.steer_max}")
        if not self.v_min < self.v_max:
            raise ValueError(
                f"need env.action.v_min < env.action.v_max, got {self.v_min}, {self.v_max}"
            )

    def to_command(self, action: np.ndarray) -> tuple[float, float]:
        """Normalised action -> (steering angle rad, target speed m/s), clipped to the limits.

        A non-finite component is never passed on: NaN steering reads as straight ahead and NaN
        speed as the allowed speed closest to standstill."""
        a0, a1 = np.asarray(action, dtype=np.float64).reshape(2).tolist()
        # plain floats: this runs every control step, and numpy's scalar clip costs 10x more
        steer_a = min(1.0, max(-1.0, a0)) if math.isfinite(a0) else 0.0
        if math.isfinite(a1):
            speed = self.v_min + 0.5 * (min(1.0, max(-1.0, a1)) + 1.0) * (self.v_max - self.v_min)
        else:
            speed = min(self.v_max, max(self.v_min, 0.0))
        return steer_a * self.steer_max, speed

    def to_action(self, steer: float, speed: float) -> np.ndarray:
        """(steering angle, target speed) -> normalised action, clipped to [-1, 1]."""
        a0 = steer / self.steer_max
        a1 = 2.0 * (speed - self.v_min) / (self.v_max - self.v_min) - 1.0
        return np.clip(np.array([a0, a1], dtype=np.float32), -1.0, 1.0)
