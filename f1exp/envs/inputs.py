"""What RaceEnv.reset accepts: its options, checked before any state changes.

A bad reset option is the caller's bug: a ValueError that names the option, raised before the
env is touched, so the env stays usable. (Actions follow one rule for the env and the ROS node,
ActionScaler.clean: a wrong shape is a ValueError, a non-finite component is replaced and
counted.)
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

RESET_OPTIONS = ("pose", "speed")


def check_reset_options(
    options: Mapping | None, default_speed: float, max_speed: float = math.inf
) -> tuple:
    """(pose or None, speed) from reset options {"pose": [x, y, yaw], "speed": m/s}."""
    options = {} if options is None else options
    if not isinstance(options, Mapping):
        raise ValueError(f"reset options must be a dict, got {type(options).__name__}")
    unknown = sorted(set(options) - set(RESET_OPTIONS))
    if unknown:
        raise ValueError(
            f"unknown reset option(s) {unknown}: use 'pose' ([x, y, yaw], m and rad) "
            "and 'speed' (m/s)"
        )
    speed = options.get("speed", default_speed)
    try:
        speed = float(speed)
    except (TypeError, ValueError):
        raise ValueError(f"reset option 'speed' must be a number (m/s), got {speed!r}") from None
    if not (math.isfinite(speed) and 0.0 <= speed <= max_speed):
        raise ValueError(
            f"reset option 'speed' must be in [0, {max_speed}] m/s (vehicle.v_max), got {speed}"
        )
    pose = options.get("pose")
    if pose is not None:
        try:
            pose = np.asarray(pose, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"reset option 'pose' must be [x, y, yaw], got {pose!r}") from None
        if pose.shape != (3,):
            raise ValueError(f"reset option 'pose' must be [x, y, yaw], got shape {pose.shape}")
        if not np.isfinite(pose).all():
            raise ValueError(f"reset option 'pose' must be finite, got {pose.tolist()}")
    return pose, speed


def check_on_road(pose: np.ndarray, track) -> None:
    if not bool(track.contains(pose[:2])):
        raise ValueError(
            f"reset option 'pose' {pose.tolist()} puts the car off the road of track "
            f"{track.name!r} (bounds {tuple(round(b, 2) for b in track.bounds())})"
        )
