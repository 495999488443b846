"""An exact 2-D LiDAR over the wall polylines, in numpy: the fast option of sim=single_track.

Walls are vertical and beams horizontal, so a beam's range is where it first crosses a wall
polyline in the plane: the same road-side faces the shared MuJoCo ray scene is built from
(f1exp.sim.scene; parity with mj_multiRay in tests/sim/test_parity.py). Per scan:

1. keep the segments whose road side faces the sensor (a beam from the road meets a wall's road
   side first) and that may come within max_range;
2. each segment covers the beams between its end points' bearings (plus one beam each side,
   so a beam through a vertex is tested against both segments): every (beam, segment) pair is
   intersected exactly and each beam keeps its nearest hit.

One pass: a near/far split as in f1exp.sim.raycast costs more here than it saves (measured:
oval 204 us one pass against 309 us in two; Spielberg 304 against 399; mj_multiRay 553 and 718
us, CPU time per 1080-beam scan on the 2-core machine).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.wall_pieces import away_from_road, validate_walls

TWO_PI = 2.0 * math.pi


class PlanarRayCaster:
    """Ranges (m) of the LiDAR's beams from a pose, capped at max_range (RayCaster's contract)."""

    def __init__(self, walls: Sequence[np.ndarray], lidar: LidarSensor) -> None:
        polys = validate_walls(walls)
        self.start = np.vstack(polys)
        self.edge = np.vstack([np.roll(p, -1, axis=0) - p for p in polys])
        self.normal = np.vstack(away_from_road(polys))
        # a segment starting farther than max_range + its length is out of range
        self._reach = lidar.max_range + np.hypot(self.edge[:, 0], self.edge[:, 1])
        self.lidar = lidar
        angles = lidar.angles()
        self._cos, self._sin = np.cos(angles), np.sin(angles)

    def cast(self, pose: np.ndarray) -> np.ndarray:
        x, y, yaw = (float(v) for v in pose)
        c, s = math.cos(yaw), math.sin(yaw)
        lidar = self.lidar
        inc, half, beams = lidar.angle_increment, 0.5 * lidar.fov, lidar.beams
        out = np.full(beams, lidar.max_range)
        a = self.start - (x + lidar.offset * c, y + lidar.offset * s)  # starts seen from sensor
        keep = np.einsum("ij,ij->i", a, self.normal) > 0.0  # road side towards the sensor
        keep &= np.hypot(a[:, 0], a[:, 1]) < self._reach
        a, e = a[keep], self.edge[keep]
        b = a + e
        bearing_a = np.arctan2(a[:, 1], a[:, 0]) - yaw
        bearing_b = np.arctan2(b[:, 1], b[:, 0]) - yaw
        bearing_a = (bearing_a + math.pi) % TWO_PI - math.pi
        sweep = (bearing_b - bearing_a + math.pi) % TWO_PI - math.pi  # < pi: seen from outside
        low = np.where(sweep >= 0.0, bearing_a, bearing_a + sweep)
        high = low + np.abs(sweep)
        seg = np.arange(len(a))
        # An arc across the back (bearing +-pi) continues on the other side: a second interval.
        over, under = high > math.pi, low < -math.pi
        low = np.concatenate([low, low[over] - TWO_PI, low[under] + TWO_PI])
        high = np.concatenate([high, high[over] - TWO_PI, high[under] + TWO_PI])
        seg = np.concatenate([seg, seg[over], seg[under]])
        first = np.clip(np.floor((low + half) / inc).astype(np.int64), 0, beams)
        last = np.clip(np.ceil((high + half) / inc).astype(np.int64), -1, beams - 1)
        span = np.maximum(last - first + 1, 0)
        total = int(span.sum())
        if not total:
            return out
        pair_seg = np.repeat(seg, span)
        beam = np.repeat(first - np.cumsum(span) + span, span) + np.arange(total)
        dx = (c * self._cos - s * self._sin)[beam]  # beam directions in the world frame
        dy = (s * self._cos + c * self._sin)[beam]
        ax, ay, ex, ey = a[pair_seg, 0], a[pair_seg, 1], e[pair_seg, 0], e[pair_seg, 1]
        den = dx * ey - dy * ex  # beam t d meets segment a + w e where t d - w e = a
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (ax * ey - ay * ex) / den
            w = (ax * dy - ay * dx) / den
        hit = (t > 0.0) & (w >= 0.0) & (w <= 1.0)
        np.minimum.at(out, beam[hit], t[hit])
        return out
