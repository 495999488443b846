"""What RaceEnv accepts: actions and reset options, checked before any state changes.

A bad action shape or a bad reset option is the caller's bug: a ValueError that names the
expected form, raised before the env is touched, so the env stays usable. A non-finite action
component is data, not a bug (a diverged policy, a NaN from a network): it is replaced, counted,
and never reaches the simulator, a reward term or the next observation.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from f1exp.envs.actions import ActionScaler

RESET_OPTIONS = ("pose", "speed")


@dataclass
class CleanAction:
    """An action in [-1, 1]^2 with every component finite, and how many were replaced."""

    action: np.ndarray  # float32 (2,)
    replaced: int


class ActionCheck:
    """Non-finite steering reads as 0 (straight ahead), non-finite speed as the allowed speed
    closest to standstill; then both are clipped to [-1, 1]."""

    def __init__(self, actions: ActionScaler) -> None:
        slowest = min(actions.v_max, max(actions.v_min, 0.0))
        self.fallback = (0.0, float(actions.to_action(0.0, slowest)[1]))

    def __call__(self, action) -> CleanAction:
        try:  # float64: a finite value beyond float32's range is clipped, not taken for inf
            a = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError):  # ragged or not numbers
            raise ValueError(
                f"action must have shape (2,) = (steering, speed) in [-1, 1], got {action!r}"
            ) from None
        if a.shape != (2,):
            raise ValueError(
                f"action must have shape (2,) = (steering, speed) in [-1, 1], got shape {a.shape}"
            )
        values, replaced = a.tolist(), 0  # plain floats: this runs every control step
        for i in (0, 1):
            if not math.isfinite(values[i]):
                values[i], replaced = self.fallback[i], replaced + 1
            values[i] = min(1.0, max(-1.0, values[i]))
        return CleanAction(np.array(values, dtype=np.float32), replaced)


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
