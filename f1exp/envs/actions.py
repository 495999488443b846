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

    def clean(self, action) -> tuple[float, float, int]:
        """(a0, a1, replaced): the action as plain floats in [-1, 1], every component finite.

        The one rule for actions from outside (env.step, the ROS node): a shape other than (2,)
        is a ValueError; a non-finite component is replaced (and counted), steering by 0
        (straight ahead) and speed by the allowed speed closest to standstill; then both are
        clipped. Computed in float64, so a finite value beyond float32's range is clipped."""
        if type(action) is np.ndarray and action.shape == (2,) and action.dtype in _FLOATS:
            a0, a1 = action.tolist()  # the policies' form: plain floats, exact, at once
        else:
            a0, a1 = _as_pair(action)
        replaced = 0
        if not math.isfinite(a0):
            a0, replaced = 0.0, 1
        if not math.isfinite(a1):
            a1, replaced = self.idle_action()[1], replaced + 1
        return min(1.0, max(-1.0, a0)), min(1.0, max(-1.0, a1)), replaced

    def idle_action(self) -> tuple[float, float]:
        """Straight ahead at the allowed speed closest to standstill: what replaces a
        non-finite action, and what a delayed action path holds before the first action."""
        slowest = min(self.v_max, max(self.v_min, 0.0))
        return 0.0, 2.0 * (slowest - self.v_min) / (self.v_max - self.v_min) - 1.0

    def command(self, a0: float, a1: float) -> tuple[float, float]:
        """A clean action (see `clean`) -> (steering angle rad, target speed m/s)."""
        return a0 * self.steer_max, self.v_min + 0.5 * (a1 + 1.0) * (self.v_max - self.v_min)

    def to_command(self, action) -> tuple[float, float]:
        """Any action -> (steering angle rad, target speed m/s), by `clean` then `command`."""
        a0, a1, _ = self.clean(action)
        return self.command(a0, a1)

    def to_action(self, steer: float, speed: float) -> np.ndarray:
        """(steering angle, target speed) -> normalised action, clipped to [-1, 1]."""
        a0 = steer / self.steer_max
        a1 = 2.0 * (speed - self.v_min) / (self.v_max - self.v_min) - 1.0
        return np.clip(np.array([a0, a1], dtype=np.float32), -1.0, 1.0)


_FLOATS = (np.dtype(np.float32), np.dtype(np.float64))  # tolist() gives their exact values


def _as_pair(action) -> tuple[float, float]:
    """Any action as two float64 values, or the ValueError of a wrong shape."""
    try:
        a = np.asarray(action, dtype=np.float64)
    except (TypeError, ValueError):  # ragged or not numbers
        raise ValueError(
            f"action must have shape (2,) = (steering, speed) in [-1, 1], got {action!r}"
        ) from None
    if a.shape != (2,):
        raise ValueError(
            f"action must have shape (2,) = (steering, speed) in [-1, 1], got shape {a.shape}"
        )
    a0, a1 = a.tolist()
    return a0, a1
