"""The observation contract: what an agent's observation is, owned by one object.

`ObservationContract.from_env(cfg.env)` holds the LiDAR geometry and its pooling
(`ObservedScan`), the speed and steering scales and the action envelope; the env, the ROS 2
driver node, every policy and the DreamerV3 scan images use it, and a checkpoint carries it
(`to_dict`), so a policy is driven under the contract it was trained with.

Keys of the observation (all float32 1-D):
- `lidar` (beams // downsample,): the scan after `preprocess_scan`, in [0, 1] of max range;
- `speed` (1,): signed speed along the heading divided by `speed_scale` (about [-1, 1]);
- `steering` (1,): the current front-wheel angle divided by the steering limit, in [-1, 1];
- `prev_action` (2,): the previous normalised action, so a recurrent policy sees its own command.

Observed beam j stands for the min-pooled group of raw beams j*downsample .. (j+1)*downsample-1,
so its angle is the mean of theirs (raw beam i at `-fov/2 + i * fov/(beams-1)`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium import spaces

from f1exp.sensors.lidar import beam_angles, preprocess_scan

# Each field's key under the root config's `env` node (conf/env/default.yaml).
SCAN_KEYS = {
    "beams": "lidar.beams",
    "fov": "lidar.fov",
    "max_range": "lidar.max_range",
    "min_range": "lidar.min_range",
    "offset": "lidar.offset",
    "downsample": "lidar.downsample",
}
SCALE_KEYS = {
    "speed_scale": "speed_scale",
    "steer_max": "action.steer_max",
    "v_min": "action.v_min",
    "v_max": "action.v_max",
}


def _select(node: Mapping, key: str, where: str):
    value: Any = node
    for part in key.split("."):
        if not isinstance(value, Mapping) or part not in value:
            raise KeyError(f"{where}.{key} is missing (conf/env/default.yaml has it)")
        value = value[part]
    return value


@dataclass(frozen=True)
class ObservedScan:
    """The scan the agent observes: the sensor's beam geometry and the min-pooling onto
    beams // downsample observed beams (env.lidar.*). The one place the beam count, the field
    of view, the ranges and the pooling are checked."""

    beams: int  # raw beams of the sensor (env.lidar.beams)
    fov: float  # rad (env.lidar.fov)
    max_range: float  # m, the range that reads 1.0 (env.lidar.max_range)
    min_range: float  # m (env.lidar.min_range)
    offset: float  # m, sensor ahead of base_link (env.lidar.offset)
    downsample: int  # raw beams per observed beam (env.lidar.downsample)

    def __post_init__(self) -> None:
        if self.beams < 2:
            raise ValueError(f"env.lidar.beams must be >= 2, got {self.beams}")
        if self.downsample < 1 or self.beams % self.downsample:
            raise ValueError(
                f"env.lidar.downsample={self.downsample} must be >= 1 and divide "
                f"env.lidar.beams={self.beams}"
            )
        if not 0.0 < self.fov <= 2.0 * math.pi:
            raise ValueError(f"env.lidar.fov must be in (0, 2*pi], got {self.fov}")
        if not 0.0 <= self.min_range < self.max_range:
            raise ValueError(
                f"need 0 <= env.lidar.min_range < env.lidar.max_range, got "
                f"{self.min_range} and {self.max_range}"
            )

    @classmethod
    def from_lidar(cls, node: Mapping, where: str = "env.lidar") -> ObservedScan:
        """From an env.lidar node (the encoder configs pass it as `lidar: ${env.lidar}`)."""
        return cls(
            beams=int(_select(node, "beams", where)),
            fov=float(_select(node, "fov", where)),
            max_range=float(_select(node, "max_range", where)),
            min_range=float(_select(node, "min_range", where)),
            offset=float(_select(node, "offset", where)),
            downsample=int(_select(node, "downsample", where)),
        )

    @property
    def observed_beams(self) -> int:
        return self.beams // self.downsample

    def raw_angles(self) -> np.ndarray:
        """Angles of the sensor's beams (rad, float64, (beams,))."""
        return beam_angles(self.beams, self.fov)

    def angles(self) -> np.ndarray:
        """Observed beam angles (rad, float64, (observed_beams,)): the mean of each group."""
        return self.raw_angles().reshape(self.observed_beams, self.downsample).mean(axis=1)

    def angle_increment(self) -> float:
        """Spacing of the observed beams: `downsample` raw increments."""
        return self.downsample * self.fov / (self.beams - 1)

    def observe(self, scan: np.ndarray) -> np.ndarray:
        """The `lidar` observation of a raw scan (m): the shared `preprocess_scan`."""
        return preprocess_scan(scan, self.max_range, self.downsample)


@dataclass(frozen=True)
class ObservationContract:
    """What a policy's observations and actions mean: the observed scan, the speed and
    steering scales, the action envelope (env.lidar.*, env.speed_scale, env.action.*).

    A checkpoint stores `to_dict()`; two contracts are the same policy interface exactly when
    they are equal; `differences` names the keys where they are not."""

    scan: ObservedScan
    speed_scale: float  # m/s: observation speed = speed / speed_scale (env.speed_scale)
    steer_max: float  # rad: observation steering = angle / steer_max (env.action.steer_max)
    v_min: float  # m/s, target speed at a1 = -1 (env.action.v_min)
    v_max: float  # m/s, target speed at a1 = +1 (env.action.v_max)

    def __post_init__(self) -> None:
        if not self.speed_scale > 0.0:
            raise ValueError(f"env.speed_scale must be > 0 m/s, got {self.speed_scale}")
        if not self.steer_max > 0.0:
            raise ValueError(f"env.action.steer_max must be > 0, got {self.steer_max}")

    # -- building and storing ------------------------------------------------------------------

    @classmethod
    def from_dict(cls, env: Mapping, where: str = "env") -> ObservationContract:
        """From an env-shaped mapping: the `env` config node, a saved config's env, or
        `to_dict()`'s output (other keys ignored; a missing one is a KeyError naming it)."""
        return cls(
            scan=ObservedScan.from_lidar(_select(env, "lidar", where), f"{where}.lidar"),
            **{f: float(_select(env, key, where)) for f, key in SCALE_KEYS.items()},
        )

    from_env = from_dict  # the spelling for the composed config's env node

    def to_dict(self) -> dict[str, Any]:
        """Plain data in the env node's shape (for checkpoints): from_dict(to_dict()) == self."""
        out: dict[str, Any] = {}
        for key, value in self.items():
            parent, _, leaf = key.rpartition(".")
            (out.setdefault(parent, {}) if parent else out)[leaf] = value
        return out

    def items(self) -> list[tuple[str, Any]]:
        """(key under env, value) of every setting, in a fixed order."""
        scan = [(key, getattr(self.scan, f)) for f, key in SCAN_KEYS.items()]
        return scan + [(key, getattr(self, f)) for f, key in SCALE_KEYS.items()]

    def differences(self, other: ObservationContract) -> list[tuple[str, Any, Any]]:
        """(key under env, this value, other's value) wherever the two differ."""
        theirs = dict(other.items())
        return [(k, v, theirs[k]) for k, v in self.items() if v != theirs[k]]

    # -- what the agent sees -------------------------------------------------------------------

    def observation_space(self) -> spaces.Dict:
        return spaces.Dict(
            {
                "lidar": spaces.Box(0.0, 1.0, (self.scan.observed_beams,), np.float32),
                "speed": spaces.Box(-np.inf, np.inf, (1,), np.float32),
                "steering": spaces.Box(-1.0, 1.0, (1,), np.float32),
                "prev_action": spaces.Box(-1.0, 1.0, (2,), np.float32),
            }
        )

    def observed_angles(self) -> np.ndarray:
        """The angle of each observed (pooled) beam, rad: the `lidar` key's geometry."""
        return self.scan.angles()

    def observe(
        self,
        scan: np.ndarray,
        speed: float,
        steering: float,
        prev_action: np.ndarray,
        lidar: np.ndarray | None = None,
    ) -> dict[str, np.ndarray]:
        """Raw scan (m), speed (m/s), steering angle (rad) and last action -> observation.
        `lidar`: the scan's `self.scan.observe(scan)` where the caller pooled it already."""
        speed, steering = float(speed), float(steering)
        speed = speed if math.isfinite(speed) else 0.0
        steering = steering / self.steer_max if math.isfinite(steering) else 0.0
        steering = min(1.0, max(-1.0, steering))
        p0, p1 = np.asarray(prev_action, dtype=np.float32).reshape(2).tolist()
        return {
            "lidar": self.scan.observe(scan) if lidar is None else lidar,
            "speed": np.array([speed / self.speed_scale], dtype=np.float32),
            "steering": np.array([steering], dtype=np.float32),
            "prev_action": np.array([_unit(p0), _unit(p1)], dtype=np.float32),
        }


def _unit(v: float) -> float:
    """Clip to [-1, 1]; NaN reads as 0 (no command). Plain floats: cheaper than numpy here."""
    return 0.0 if math.isnan(v) else min(1.0, max(-1.0, v))
