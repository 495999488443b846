"""Domain randomisation: per episode, the car's physics, the LiDAR's faults and control latency.

`randomize=` (conf/randomize/) names the parameters to draw and their [low, high] ranges; the
env draws them at every reset from its own seeded generator (so a seed fixes the episode's car)
and reports the draw in info["domain"]. Parameters (those not named keep their nominal value):

    friction_scale    x vehicle.mu: tyre-road friction (both sims' tyres)
    mass_scale        x vehicle.m; the yaw inertia is kept (the extra mass sits at the CoG)
    accel_scale       x vehicle.a_max: the motor's acceleration limit
    top_speed         m/s: the motor's top speed (vehicle.v_max of the car, not the actions')
    steer_max_scale   x vehicle.s_max and s_min: the steering angle limit
    steer_rate_scale  x vehicle.sv_max and sv_min: the steering servo's rate limit
    lidar_noise_std   m: Gaussian range noise (in place of env.lidar.noise_std)
    lidar_dropout     probability that a beam returns nothing (it reads max range)
    latency_steps     control steps between an action and the car receiving it (integers)

The vehicle parameters reach the simulator through SimBackend.set_vehicle, the LiDAR ones
through the episode's LidarSensor, the latency through the env's action path (ActionDelay).
"""

from __future__ import annotations

import dataclasses
import math
from collections import deque
from collections.abc import Mapping, Sequence

import numpy as np

from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.vehicle import VehicleParams

SCALES = ("friction_scale", "mass_scale", "accel_scale", "steer_max_scale", "steer_rate_scale")
VEHICLE = (*SCALES, "top_speed")
LIDAR = ("lidar_noise_std", "lidar_dropout")
PARAMETERS = (*VEHICLE, *LIDAR, "latency_steps")
# (lowest allowed low, highest allowed high, whether 'low' itself is allowed)
_BOUNDS = {
    **{name: (0.0, math.inf, False) for name in (*SCALES, "top_speed")},
    "lidar_noise_std": (0.0, math.inf, True),
    "lidar_dropout": (0.0, 1.0, True),
    "latency_steps": (0, math.inf, True),
}


def _check(name: str, value) -> tuple[float, float]:
    key = f"randomize.ranges.{name}"
    if name not in _BOUNDS:
        raise ValueError(f"{key}: unknown parameter; known: {', '.join(PARAMETERS)}")
    try:
        low, high = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{key} must be [low, high], got {value!r}") from None
    floor, ceiling, floor_allowed = _BOUNDS[name]
    if not (math.isfinite(low) and math.isfinite(high)):
        raise ValueError(f"{key} must be finite, got {value!r}")
    if low > high:
        raise ValueError(f"{key}: low {low} > high {high}")
    if low < floor or (low == floor and not floor_allowed) or high > ceiling:
        side = ">=" if floor_allowed else ">"
        raise ValueError(f"{key} must lie in ({side} {floor}, <= {ceiling}), got {value!r}")
    if name == "latency_steps" and not (low.is_integer() and high.is_integer()):
        raise ValueError(f"{key} must be whole control steps, got {value!r}")
    return low, high


class DomainRandomizer:
    """`ranges`: {parameter: [low, high]}, drawn uniformly (latency_steps: integers, both ends
    included). Empty: every episode runs the nominal car and sensor (randomize=none)."""

    def __init__(self, ranges: Mapping[str, Sequence[float]] | None = None) -> None:
        ranges = {} if ranges is None else dict(ranges)
        self.ranges = {name: _check(name, ranges[name]) for name in ranges}

    def sample(self, rng: np.random.Generator) -> dict[str, float]:
        """One draw per configured parameter, in PARAMETERS order (none: no random numbers)."""
        out = {}
        for name in PARAMETERS:
            if name not in self.ranges:
                continue
            low, high = self.ranges[name]
            if name == "latency_steps":
                out[name] = int(rng.integers(int(low), int(high) + 1))
            else:
                out[name] = float(rng.uniform(low, high))
        return out


def changes_vehicle(draw: Mapping[str, float]) -> bool:
    return any(name in draw for name in VEHICLE)


def randomized_vehicle(nominal: VehicleParams, draw: Mapping[str, float]) -> VehicleParams:
    """The nominal car with the draw's physics applied (see the module docstring)."""
    steer, rate = draw.get("steer_max_scale", 1.0), draw.get("steer_rate_scale", 1.0)
    return dataclasses.replace(
        nominal,
        mu=nominal.mu * draw.get("friction_scale", 1.0),
        m=nominal.m * draw.get("mass_scale", 1.0),
        a_max=nominal.a_max * draw.get("accel_scale", 1.0),
        v_max=draw.get("top_speed", nominal.v_max),
        s_min=nominal.s_min * steer,
        s_max=nominal.s_max * steer,
        sv_min=nominal.sv_min * rate,
        sv_max=nominal.sv_max * rate,
    )


def randomized_lidar(nominal: LidarSensor, draw: Mapping[str, float]) -> LidarSensor:
    """The nominal sensor with the draw's noise and dropout."""
    return dataclasses.replace(
        nominal,
        noise_std=draw.get("lidar_noise_std", nominal.noise_std),
        dropout=draw.get("lidar_dropout", nominal.dropout),
    )


class ActionDelay:
    """A FIFO of `steps` commands: `__call__(command)` returns the one given `steps` calls ago;
    until then the `idle` command (what the car does before any command reaches it)."""

    def __init__(self, steps: int, idle: tuple[float, float]) -> None:
        if steps < 0:
            raise ValueError(f"latency_steps must be >= 0, got {steps}")
        self.steps = int(steps)
        self._queue: deque[tuple[float, float]] = deque([idle] * self.steps)

    def __call__(self, command: tuple[float, float]) -> tuple[float, float]:
        if not self.steps:
            return command
        self._queue.append(command)
        return self._queue.popleft()
