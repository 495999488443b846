"""Follow-the-gap: the classic F1TENTH reactive driver, as a baseline `Policy`.

Per scan: keep the forward field of view; widen every obstacle edge ("disparity": neighbouring
beams that differ by more than `disparity_threshold`) by `bubble_radius` on its far side, so a
ray that grazes a wall's end no longer looks free (the disparity-extender refinement, without
which the car cuts corners into the inner wall); zero a bubble of the same radius around the
closest point; find the widest run of beams farther than `gap_threshold`, and steer toward the
deepest point of that gap (averaged over the beams within `aim_window` metres of the deepest).
Speed falls with the steering angle and with the free distance straight ahead.
"""

from __future__ import annotations

import numpy as np

from f1exp.agents.policy import Policy, PolicyContext


class FollowTheGap(Policy):
    """conf/agent/ftg.yaml: `policy` holds the settings below; `context` the beam geometry."""

    def __init__(
        self,
        context: PolicyContext,
        field_of_view: float,
        bubble_radius: float,
        disparity_threshold: float,
        gap_threshold: float,
        aim_window: float,
        steer_gain: float,
        speed_max: float,
        speed_min: float,
        corner_slowdown: float,
        brake_distance: float,
    ) -> None:
        self.angles = context.contract.observed_angles()  # of the `lidar` key's beams
        self.max_range = context.contract.scan.max_range
        self.actions = context.actions
        self.forward = np.abs(self.angles) <= 0.5 * field_of_view
        self.bubble_radius = bubble_radius
        self.disparity_threshold = disparity_threshold
        self.gap_threshold = gap_threshold
        self.aim_window = aim_window
        self.steer_gain = steer_gain
        self.speed_max = speed_max
        self.speed_min = speed_min
        self.corner_slowdown = corner_slowdown
        self.brake_distance = brake_distance
        self.increment = float(np.mean(np.diff(self.angles)))

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        ranges = np.asarray(obs["lidar"], dtype=np.float64) * self.max_range
        free = np.where(self.forward, self._extend_disparities(ranges), 0.0)

        # Bubble: zero every beam whose hit point lies within bubble_radius of the closest one.
        idx = np.flatnonzero(self.forward)
        closest = idx[np.argmin(ranges[idx])]
        d = max(ranges[closest], 1e-3)
        half_width = np.arctan2(self.bubble_radius, d)
        free[np.abs(self.angles - self.angles[closest]) <= half_width] = 0.0

        start, stop = _widest_run(free > self.gap_threshold)
        if stop <= start:  # boxed in: head for the farthest beam we have
            target_angle = self.angles[int(np.argmax(ranges * self.forward))]
        else:
            gap = free[start:stop]
            deep = gap >= gap.max() - self.aim_window
            target_angle = float(np.mean(self.angles[start:stop][deep]))

        steer = float(np.clip(self.steer_gain * target_angle, -1.0, 1.0)) * self.actions.steer_max
        ahead = float(np.min(ranges[np.abs(self.angles) <= 2 * abs(self.increment) + 1e-9]))
        corner = 1.0 - self.corner_slowdown * abs(steer) / self.actions.steer_max
        brake = min(1.0, ahead / self.brake_distance)
        speed = self.speed_min + (self.speed_max - self.speed_min) * max(0.0, corner) * brake
        return self.actions.to_action(steer, speed)

    def _extend_disparities(self, ranges: np.ndarray) -> np.ndarray:
        out = ranges.copy()
        jumps = np.flatnonzero(np.abs(np.diff(ranges)) > self.disparity_threshold)
        for i in jumps:
            near = min(ranges[i], ranges[i + 1])
            n = int(np.ceil(np.arctan2(self.bubble_radius, near) / abs(self.increment)))
            if ranges[i + 1] > ranges[i]:  # far side is to the left (higher indices)
                out[i + 1 : i + 1 + n] = np.minimum(out[i + 1 : i + 1 + n], near)
            else:
                lo = max(0, i + 1 - n)
                out[lo : i + 1] = np.minimum(out[lo : i + 1], near)
        return out


def _widest_run(mask: np.ndarray) -> tuple[int, int]:
    """[start, stop) of the longest run of True in mask; (0, 0) if there is none."""
    padded = np.concatenate([[False], mask, [False]]).astype(np.int8)
    edges = np.flatnonzero(np.diff(padded))
    if edges.size == 0:
        return 0, 0
    starts, stops = edges[0::2], edges[1::2]
    k = int(np.argmax(stops - starts))
    return int(starts[k]), int(stops[k])
