"""The PID wall follower of the guide the project grew from (../shared/seed/, chapter 4), as a
baseline `Policy`: the F1TENTH course's first driver.

Two beams towards one wall, b at 90 degrees to the side and a at `beam_spread` from it towards
the front, give the wall's angle alpha = atan((a cos(theta) - b) / (a sin(theta))) and the
distance to it now, D = b cos(alpha), and `lookahead` metres further on, D + L sin(alpha). The
error is the wanted distance minus that, and a PID on it steers (the integral clipped as in the
guide). Speed falls in steps with the steering angle. A beam that is NaN or infinite (no
return, or beyond the range) reads as the sensor's range, as the env's preprocessing reads it.
"""

from __future__ import annotations

import math

import numpy as np

from f1exp.agents.policy import Policy, PolicyContext

SIDES = {"left": 1.0, "right": -1.0}


class WallFollow(Policy):
    """conf/agent/wall_follow.yaml: `policy` holds the settings below; `context` the beams.

    side: left | right, the wall followed. distance: m wanted from it.
    beam_spread: rad between beam b (at 90 degrees) and beam a, towards the front.
    lookahead: m ahead at which the distance is predicted.
    kp, ki, kd: PID gains (rad of steering per m, per m s, per m/s); integral_limit: rad.
    dt: s between two calls (the env's control period).
    steer_breaks: rad, ascending; speeds: m/s, one more than breaks: speeds[k] while
        |steering| is below steer_breaks[k], the last one beyond.
    """

    def __init__(
        self,
        context: PolicyContext,
        side: str,
        distance: float,
        beam_spread: float,
        lookahead: float,
        kp: float,
        ki: float,
        kd: float,
        integral_limit: float,
        dt: float,
        steer_breaks: list[float],
        speeds: list[float],
    ) -> None:
        if side not in SIDES:
            raise ValueError(f"agent.policy.side must be one of {list(SIDES)}, got {side!r}")
        if len(speeds) != len(steer_breaks) + 1:
            raise ValueError("agent.policy.speeds needs one entry more than steer_breaks")
        if not (0 < beam_spread < math.pi / 2 and dt > 0):
            raise ValueError("agent.policy: need 0 < beam_spread < pi/2 rad and dt > 0")
        self.angles = context.contract.observed_angles()  # of the `lidar` key's beams
        self.max_range = context.contract.scan.max_range
        self.actions = context.actions
        self.sign = SIDES[side]
        self.distance, self.spread, self.lookahead = distance, beam_spread, lookahead
        self.gains, self.integral_limit, self.dt = (kp, ki, kd), integral_limit, dt
        self.steer_breaks, self.speeds = list(steer_breaks), list(speeds)
        self.reset()

    def reset(self) -> None:
        self.integral = 0.0
        self.prev_error: float | None = None

    def get_range(self, ranges: np.ndarray, angle: float) -> float:
        """The range (m) of the beam nearest to `angle`; NaN and inf read as the sensor's range,
        negative values as 0."""
        r = float(ranges[int(np.argmin(np.abs(self.angles - angle)))])
        if math.isnan(r):
            return self.max_range
        return min(max(r, 0.0), self.max_range)

    def error(self, ranges: np.ndarray) -> float:
        """Wanted distance minus the distance to the wall `lookahead` metres ahead, m."""
        b = self.get_range(ranges, self.sign * math.pi / 2)
        a = self.get_range(ranges, self.sign * (math.pi / 2 - self.spread))
        alpha = math.atan2(a * math.cos(self.spread) - b, a * math.sin(self.spread))
        return self.distance - (b * math.cos(alpha) + self.lookahead * math.sin(alpha))

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        ranges = np.asarray(obs["lidar"], dtype=np.float64) * self.max_range
        error = self.error(ranges)
        kp, ki, kd = self.gains
        self.integral += ki * error * self.dt
        self.integral = min(max(self.integral, -self.integral_limit), self.integral_limit)
        rate = 0.0 if self.prev_error is None else (error - self.prev_error) / self.dt
        self.prev_error = error
        # Too close (error > 0) to a left wall means steering right, to a right wall left.
        steer = -self.sign * (kp * error + self.integral + kd * rate)
        steer = min(max(steer, -self.actions.steer_max), self.actions.steer_max)
        band = sum(abs(steer) >= b for b in self.steer_breaks)
        return self.actions.to_action(steer, self.speeds[band])
