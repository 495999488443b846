"""Pure pursuit along a racing line: the classical F1TENTH racing stack, as a baseline `Policy`.

The car's rear axle (base_link, from the pose its caller adds: Policy.uses_pose) chases the
point of the line one lookahead distance ld away, ahead of the nearest point; ld grows with
speed (ld = min + gain x v, clipped), so the car cuts less and oscillates less when fast. The
arc of the kinematic bicycle through both points needs the steering angle
steer = atan(2 L sin(alpha) / ld), alpha the angle of the target from the heading, L the
wheelbase; a car whose tyres slip needs K v^2 kappa more (K its understeer gradient, kappa
= 2 sin(alpha) / ld the arc's curvature), else it runs wide in fast corners. The target
speed is the line's, read `speed_preview` seconds ahead (the speed controller lags), times
`speed_factor` on a raceline; on a centerline (a circuit without a raceline, or
reference=centerline) it comes from curvature and acceleration limits. Off the line (a start
away from it) the lookahead grows with the distance to it and the speed is capped, so that it
joins the line at a shallow angle instead of overshooting into a wall the line runs close to.
"""

from __future__ import annotations

import math

import numpy as np

from f1exp.agents.policy import POSE, Policy, PolicyContext
from f1exp.tracks.raceline import Raceline

REFERENCES = ("raceline", "centerline")


def pursuit_curvature(pose: np.ndarray, target: np.ndarray) -> float:
    """Curvature (1/m, > 0 = left) of the arc tangent to the heading at the rear axle, pose
    [x, y, yaw], through `target` [x, y]: 2 sin(alpha) / ld."""
    dx, dy = float(target[0] - pose[0]), float(target[1] - pose[1])
    ld = math.hypot(dx, dy)
    if ld == 0.0:
        return 0.0
    return 2.0 * math.sin(math.atan2(dy, dx) - float(pose[2])) / ld


def pursuit_steer(pose: np.ndarray, target: np.ndarray, wheelbase: float) -> float:
    """Steering angle (rad) whose kinematic-bicycle arc takes the rear axle at pose [x, y, yaw]
    through `target` [x, y]: atan(2 L sin(alpha) / ld)."""
    return math.atan(wheelbase * pursuit_curvature(pose, target))


class PurePursuit(Policy):
    """conf/agent/pure_pursuit.yaml: the track to follow and the settings below.

    reference: raceline (the track's; its centerline where it has none) | centerline.
    lf, lr: centre of gravity to front / rear axle, m (the wheelbase is their sum).
    lookahead_min, lookahead_gain, lookahead_max: ld = clip(min + gain x speed, min, max), m, s.
    speed_factor: multiplies the raceline's speeds.
    speed_preview: s of driving ahead of the nearest point at which the target speed is read.
    search_window: m of line each side of the last nearest point searched for the next one.
    understeer_gradient: rad of steering per m/s^2 of lateral acceleration that the car needs
        beyond the kinematic angle (0: a kinematic car).
    latency: s from a command to its effect (control period, steering delay and rate): the
        pursuit starts from the pose predicted that far ahead.
    lookahead_offset_gain: m of lookahead added per m of distance from the line.
    join_distance, join_heading, leave_distance, rejoin_speed: until the car is within
        join_distance (m) of the line and join_heading (rad) of its direction (after a start
        away from it), and again once farther than leave_distance (m) from it, the target speed
        is at most rejoin_speed (m/s): it joins the line without overshooting into a wall the
        line runs close to.
    centerline: the speed profile on a centerline: Raceline.from_path's limits.
    """

    uses_pose = True

    def __init__(
        self,
        context: PolicyContext,
        track,
        reference: str,
        lf: float,
        lr: float,
        lookahead_min: float,
        lookahead_gain: float,
        lookahead_max: float,
        speed_factor: float,
        speed_preview: float,
        search_window: float,
        understeer_gradient: float,
        latency: float,
        lookahead_offset_gain: float,
        join_distance: float,
        join_heading: float,
        leave_distance: float,
        rejoin_speed: float,
        centerline: dict,
    ) -> None:
        if reference not in REFERENCES:
            raise ValueError(f"agent.policy.reference must be one of {REFERENCES}: {reference!r}")
        if not 0 < lookahead_min <= lookahead_max:
            raise ValueError("need 0 < agent.policy.lookahead_min <= agent.policy.lookahead_max")
        if not (speed_factor > 0 and search_window > 0 and speed_preview >= 0):
            raise ValueError(
                "agent.policy: need speed_factor, search_window > 0, speed_preview >= 0"
            )
        self.reference, self.speed_factor, self.centerline = reference, speed_factor, centerline
        self.search_window, self.lookahead_max = search_window, lookahead_max
        self.wheelbase = lf + lr
        self.understeer = understeer_gradient
        self.latency = latency
        self.rejoin = (join_distance, join_heading, leave_distance, rejoin_speed)
        self.offset_gain = lookahead_offset_gain
        self.lookahead = (lookahead_min, lookahead_gain, lookahead_max)
        self.speed_preview = speed_preview
        self.speed_scale = context.contract.speed_scale
        self.actions = context.actions
        self.use_track(track)

    def use_track(self, track) -> None:
        """Follow `track`'s raceline (or its centerline's speed profile) from now on."""
        if self.reference == "raceline" and track.raceline is not None:
            line = track.raceline
            self.speeds = line.speed * self.speed_factor
        else:
            line = Raceline.from_path(
                track.centerline, source=f"{track.name} centerline", **self.centerline
            )
            self.speeds = line.speed
        self.line = line
        self.xy, self.s, self.length = line.xy, line.s, line.length
        spacing = self.length / len(self.xy)
        self.window = max(2, int(math.ceil(self.search_window / spacing)))
        # Points ahead of the nearest one that can hold the target (twice the longest reach).
        self.ahead = int(math.ceil(2.0 * self.lookahead_max / spacing)) + 2
        self.reset()

    def reset(self) -> None:
        self._near = None
        self._joined = False

    def nearest(self, xy: np.ndarray) -> int:
        """Index of the line's point nearest to xy: near the last one found, or over the whole
        line on the first call after `reset` and whenever that minimum sits on the window's edge."""
        n = len(self.xy)
        if self._near is not None:
            idx = (self._near + np.arange(-self.window, self.window + 1)) % n
            d2 = np.sum((self.xy[idx] - xy) ** 2, axis=1)
            j = int(np.argmin(d2))
            if 0 < j < 2 * self.window:
                self._near = int(idx[j])
                return self._near
        self._near = int(np.argmin(np.sum((self.xy - xy) ** 2, axis=1)))
        return self._near

    def predict(self, pose: np.ndarray, speed: float, steering: float) -> np.ndarray:
        """Where the rear axle will be after `latency` s on the kinematic bicycle's arc at the
        present speed and steering: the pose a command sent now starts to act from."""
        if self.latency == 0.0:
            return pose
        turn = speed * math.tan(steering) / self.wheelbase * self.latency
        step, mid = speed * self.latency, pose[2] + 0.5 * turn
        return np.array(
            [pose[0] + step * math.cos(mid), pose[1] + step * math.sin(mid), pose[2] + turn]
        )

    def heading_error(self, pose: np.ndarray, near: int) -> float:
        """The car's heading minus the line's direction at point `near`, in [-pi, pi)."""
        d = self.xy[(near + 1) % len(self.xy)] - self.xy[near]
        return (pose[2] - math.atan2(d[1], d[0]) + math.pi) % (2 * math.pi) - math.pi

    def offset(self, xy: np.ndarray, near: int) -> float:
        """Distance (m) from xy to the line: to the nearer of the two segments at point `near`."""
        n = len(self.xy)
        a = self.xy[[(near - 1) % n, near]]
        d = self.xy[[near, (near + 1) % n]] - a
        t = np.clip(np.einsum("ij,ij->i", xy - a, d) / np.einsum("ij,ij->i", d, d), 0.0, 1.0)
        return float(np.min(np.hypot(*(a + t[:, None] * d - xy).T)))

    def target(self, xy: np.ndarray, near: int, ld: float) -> np.ndarray:
        """The first point of the line after `near` at distance ld from xy (on the segment where
        the distance crosses ld), or the farthest point looked at if none is that far."""
        idx = (near + np.arange(self.ahead + 1)) % len(self.xy)
        pts = self.xy[idx]
        far = np.flatnonzero(np.hypot(*(pts - xy).T) >= ld)
        if len(far) == 0:
            return pts[-1]
        j = int(far[0])
        if j == 0:
            return pts[0]
        a, d = pts[j - 1] - xy, pts[j] - pts[j - 1]
        # |a + t d| = ld: the larger root of the quadratic, a lies inside the circle
        qa, qb, qc = d @ d, 2.0 * (a @ d), a @ a - ld * ld
        t = (-qb + math.sqrt(max(qb * qb - 4.0 * qa * qc, 0.0))) / (2.0 * qa)
        return pts[j - 1] + min(max(t, 0.0), 1.0) * d

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        if POSE not in obs:
            raise ValueError("PurePursuit needs obs['pose'] = [x, y, yaw] (see Policy.uses_pose)")
        speed = max(0.0, float(obs["speed"][0]) * self.speed_scale)
        steering = float(obs["steering"][0]) * self.actions.steer_max
        pose = np.asarray(obs[POSE], dtype=np.float64)
        pose = self.predict(pose, speed, steering)
        low, gain, high = self.lookahead
        near = self.nearest(pose[:2])
        offset = self.offset(pose[:2], near)
        # Off the line, look farther: it joins at a shallow angle instead of overshooting.
        ld = min(max(low + gain * speed, low), high) + self.offset_gain * offset
        curvature = pursuit_curvature(pose, self.target(pose[:2], near, ld))
        # The kinematic angle, plus what an understeering car needs on top: K x lateral accel.
        steer = math.atan(self.wheelbase * curvature) + self.understeer * speed**2 * curvature
        s = (self.s[near] + speed * self.speed_preview) % self.length
        ref = float(
            np.interp(s, np.append(self.s, self.length), np.append(self.speeds, self.speeds[0]))
        )
        join_distance, join_heading, leave_distance, rejoin_speed = self.rejoin
        if offset > leave_distance:
            self._joined = False
        elif offset <= join_distance and abs(self.heading_error(pose, near)) <= join_heading:
            self._joined = True
        if not self._joined:
            ref = min(ref, rejoin_speed)
        return self.actions.to_action(steer, ref)
