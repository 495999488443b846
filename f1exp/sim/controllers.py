"""Low-level controllers of the single-track backend: (target steer, target speed) -> (sv, a).

They follow f1tenth_gym (f1tenth_gym/envs/dynamic_models/utils.py `pid_steer`, `pid_accl`;
base_classes.py `RaceCar.update_pose`), evaluated once per physics step on the current state;
the dynamics then apply the CommonRoad input constraints (f1exp.sim.dynamics).

The maths are compiled functions of a parameter tuple (`params`), so that the backend's
compiled physics loop (single_track_steps.py) runs the very same code as these classes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

STEER_MODES = ("deadbeat", "bang_bang")


@dataclass(frozen=True)
class SpeedController:
    """f1tenth_gym's P speed controller, acceleration = kp (target - v), with gains

        driving forward (v > 0):   kp = forward * a_max / v_max accelerating,
                                   kp = forward * a_max / -v_min braking;
        reversing (v <= 0):        the same with `reverse` in place of `forward`.

    f1tenth_gym's factors are forward = 10, reverse = 2 (conf/sim/single_track.yaml).
    """

    a_max: float
    v_min: float  # < 0
    v_max: float  # > 0
    forward: float
    reverse: float

    def __post_init__(self) -> None:
        if not self.v_min < 0 < self.v_max:
            raise ValueError(f"need vehicle.v_min < 0 < v_max, got {self.v_min}, {self.v_max}")
        if self.forward <= 0 or self.reverse <= 0:
            raise ValueError(
                f"sim.speed_gain.forward and .reverse must be > 0, got {self.forward}, "
                f"{self.reverse}"
            )

    @property
    def params(self) -> tuple[float, ...]:
        return tuple(float(v) for v in (self.a_max, self.v_min, self.v_max, self.forward,
                                        self.reverse))  # fmt: skip

    def __call__(self, target: float, v: float) -> float:
        return acceleration(self.params, target, v)


@dataclass(frozen=True)
class SteeringController:
    """Steering velocity toward the target angle, at most |sv_max| (sv_min when turning right).

    bang_bang: f1tenth_gym's controller: full rate whenever |target - delta| > tolerance, else
        0; with a rate step sv_max * dt larger than the tolerance it chatters by up to that step
        around the target (0.032 rad at 3.2 rad/s and dt = 0.01 s).
    deadbeat: the same full rate while the error exceeds one rate step, then exactly the rate
        that lands on the target at the end of the physics step (a P controller of gain 1/dt
        with saturation): the same response to large changes, no chatter.
    """

    sv_min: float
    sv_max: float
    dt: float
    mode: str
    tolerance: float

    def __post_init__(self) -> None:
        if self.mode not in STEER_MODES:
            raise ValueError(f"sim.steering.controller must be one of {STEER_MODES}, got "
                             f"{self.mode!r}")  # fmt: skip
        if self.tolerance < 0:
            raise ValueError(f"sim.steering.tolerance must be >= 0 rad, got {self.tolerance}")

    @property
    def params(self) -> tuple[float, ...]:
        bang_bang = 1.0 if self.mode == "bang_bang" else 0.0
        return tuple(float(v) for v in (self.sv_min, self.sv_max, self.dt, self.tolerance,
                                        bang_bang))  # fmt: skip

    def __call__(self, target: float, delta: float) -> float:
        return steering_rate(self.params, target, delta)


class SteeringDelay:
    """f1tenth_gym's hidden steering delay: the controller at physics step k sees the target
    commanded at step k - steps (zero for the first `steps` steps after a reset).

    A ring of `steps` targets (`ring`, oldest at `head[0]`), arrays so that the compiled
    physics loop advances it in place."""

    def __init__(self, steps: int) -> None:
        if steps < 0:
            raise ValueError(f"sim.steer_delay_steps must be >= 0, got {steps}")
        self.steps = int(steps)
        self.ring = np.zeros(self.steps)
        self.head = np.zeros(1, np.int64)

    def reset(self) -> None:
        self.ring[:] = 0.0
        self.head[0] = 0

    def __call__(self, target: float) -> float:
        return delayed(self.ring, self.head, target)


# -- compiled maths (params: the `params` tuples above) ------------------------------------


@numba.njit(cache=True)
def acceleration(p, target, v):
    a_max, v_min, v_max, forward, reverse = p
    error = target - v
    factor = forward if v > 0.0 else reverse
    # Speeding up forward, or braking out of reverse, scales by v_max; the rest by -v_min.
    scale = v_max if error > 0.0 else -v_min
    return factor * a_max / scale * error


@numba.njit(cache=True)
def steering_rate(p, target, delta):
    sv_min, sv_max, dt, tolerance, bang_bang = p
    error = target - delta
    if bang_bang:
        if abs(error) <= tolerance:
            return 0.0
        return sv_max if error > 0.0 else sv_min
    return min(max(error / dt, sv_min), sv_max)


@numba.njit(cache=True)
def delayed(ring, head, target):
    """The target given `len(ring)` calls ago (the ring's oldest); `target` takes its place."""
    if ring.shape[0] == 0:
        return target
    h = head[0]
    oldest = ring[h]
    ring[h] = target
    head[0] = (h + 1) % ring.shape[0]
    return oldest
