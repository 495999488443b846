"""Driving in traffic: a wrapper that keeps any driver from running into a slower car ahead.

The wrapped driver picks its steering and speed as alone on the track (follow-the-gap, for
one, already steers for the widest gap: past a car when the road beside it is free). The
wrapper looks along the path the driver chose: the LiDAR beams within `sector / 2` of the
commanded front-wheel angle. If the nearest return there is closer than the distance the car
covers in `time_gap` seconds at the driver's speed plus `stop_distance`, it caps the speed to
what keeps that gap: (nearest - stop_distance) / time_gap, down to the slowest the action
allows (env.action.v_min). When the driver steers to pass, the sector swings off the car
ahead and the cap lifts. It reads only the observation, so whatever stands in the path, a
car or a wall, counts: in a bend it brakes no harder than the walls in its path demand.
"""

from __future__ import annotations

import numpy as np

from f1exp.agents.policy import Policy, PolicyContext


class GiveWay(Policy):
    """conf/agent/ftg_traffic.yaml, pure_pursuit_traffic.yaml: `driver` is the wrapped driver's
    `_partial_` node."""

    def __init__(
        self,
        context: PolicyContext,
        driver,
        sector: float,
        time_gap: float,
        stop_distance: float,
    ) -> None:
        if sector <= 0 or time_gap <= 0 or stop_distance < 0:
            raise ValueError(
                "agent.policy.sector and time_gap must be > 0 and stop_distance >= 0, got "
                f"{sector}, {time_gap}, {stop_distance}"
            )
        self.driver = driver(context=context)
        self.uses_pose = self.driver.uses_pose
        self.angles = context.contract.observed_angles()  # of the `lidar` key's beams
        self.max_range = context.contract.scan.max_range
        self.actions = context.actions
        self.half_sector = 0.5 * sector
        self.time_gap, self.stop_distance = time_gap, stop_distance

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        action = self.driver.act(obs)
        steer, speed = self.actions.to_command(action)
        path = np.abs(self.angles - steer) <= self.half_sector
        if not path.any():
            return action
        nearest = float(np.min(np.asarray(obs["lidar"], dtype=np.float64)[path])) * self.max_range
        cap = (nearest - self.stop_distance) / self.time_gap
        if speed <= cap:
            return action
        return self.actions.to_action(steer, max(cap, self.actions.v_min))

    def reset(self) -> None:
        self.driver.reset()

    def seed(self, seed: int) -> None:
        self.driver.seed(seed)

    def use_track(self, track) -> None:  # a path follower follows the new track
        self.driver.use_track(track)

    def prepare(self) -> None:
        self.driver.prepare()
