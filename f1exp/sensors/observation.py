"""The agent's observation, built the same way in simulation and on the car.

Keys (all float32 1-D):
- `lidar` (beams // downsample,): the scan after `preprocess_scan`, in [0, 1] of max range;
- `speed` (1,): signed speed along the heading divided by `speed_scale` (about [-1, 1]);
- `steering` (1,): the current front-wheel angle divided by the steering limit, in [-1, 1];
- `prev_action` (2,): the previous normalised action, so a recurrent policy sees its own command.
"""

from __future__ import annotations

import math

import numpy as np
from gymnasium import spaces

from f1exp.sensors.lidar import preprocess_scan


def observation_space(lidar_beams: int, downsample: int) -> spaces.Dict:
    n = lidar_beams // downsample
    return spaces.Dict(
        {
            "lidar": spaces.Box(0.0, 1.0, (n,), np.float32),
            "speed": spaces.Box(-np.inf, np.inf, (1,), np.float32),
            "steering": spaces.Box(-1.0, 1.0, (1,), np.float32),
            "prev_action": spaces.Box(-1.0, 1.0, (2,), np.float32),
        }
    )


def build_observation(
    scan: np.ndarray,
    speed: float,
    steering: float,
    prev_action: np.ndarray,
    *,
    max_range: float,
    downsample: int,
    speed_scale: float,
    steer_max: float,
) -> dict[str, np.ndarray]:
    """Raw scan (m), speed (m/s), steering angle (rad) and last action -> observation dict."""
    speed, steering = float(speed), float(steering)
    speed = speed if math.isfinite(speed) else 0.0
    steering = min(1.0, max(-1.0, steering / steer_max)) if math.isfinite(steering) else 0.0
    p0, p1 = np.asarray(prev_action, dtype=np.float32).reshape(2).tolist()
    return {
        "lidar": preprocess_scan(scan, max_range, downsample),
        "speed": np.array([speed / speed_scale], dtype=np.float32),
        "steering": np.array([steering], dtype=np.float32),
        "prev_action": np.array([_unit(p0), _unit(p1)], dtype=np.float32),
    }


def _unit(v: float) -> float:
    """Clip to [-1, 1]; NaN reads as 0 (no command). Plain floats: cheaper than numpy here."""
    return 0.0 if math.isnan(v) else min(1.0, max(-1.0, v))
