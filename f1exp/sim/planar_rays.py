"""An exact 2-D LiDAR over the wall polylines, in numpy: the fast option of sim=single_track.

Walls are vertical and beams horizontal, so a beam's range is where it first crosses a wall
polyline in the plane: the same road-side faces the shared MuJoCo ray scene is built from
(f1exp.sim.scene; parity with mj_multiRay in tests/sim/test_parity.py). Per scan:

1. keep the segments whose road side faces the sensor (a beam from the road meets a wall's road
   side first) and that may come within max_range;
2. each segment covers the beams between its end points' bearings (a beam through a vertex is
   tested against both segments there): every (beam, segment) pair is intersected exactly and
   each beam keeps its nearest hit.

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
    """Ranges (m) of the LiDAR's beams from a pose, capped at max_range (RayCaster's contract).

    `beam_tolerance` (in beam spacings) widens each segment's beam interval so that a beam whose
    bearing rounds to just outside a vertex is still tried against both segments there;
    `overhang` (a fraction of the segment) accepts a hit that rounds to just past an end. Both
    only close round-off cracks at vertices (a beam aimed exactly at a vertex read past the wall
    before they existed); they are far below anything a scan resolves.
    """

    def __init__(
        self,
        walls: Sequence[np.ndarray],
        lidar: LidarSensor,
        beam_tolerance: float = 1e-6,
        overhang: float = 1e-9,
    ) -> None:
        polys = validate_walls(walls)
        self.start = np.vstack(polys)
        self.edge = np.vstack([np.roll(p, -1, axis=0) - p for p in polys])
        self.normal = np.vstack(away_from_road(polys))
        first_vertex = np.cumsum([0] + [len(p) for p in polys[:-1]])
        # segment k runs from vertex k to vertex end[k] (the next one of the same polyline)
        self.end = np.concatenate(
            [f + (np.arange(len(p)) + 1) % len(p) for f, p in zip(first_vertex, polys, strict=True)]
        )
        # a segment starting farther than max_range + its length is out of range
        self._reach2 = (lidar.max_range + np.hypot(self.edge[:, 0], self.edge[:, 1])) ** 2
        self.lidar = lidar
        self.beam_tolerance, self.overhang = float(beam_tolerance), float(overhang)
        angles = lidar.angles()
        self._cos, self._sin = np.cos(angles), np.sin(angles)

    def cast(self, pose: np.ndarray) -> np.ndarray:
        x, y, yaw = (float(v) for v in pose)
        c, s = math.cos(yaw), math.sin(yaw)
        lidar = self.lidar
        inc, half, beams = lidar.angle_increment, 0.5 * lidar.fov, lidar.beams
        out = np.full(beams, lidar.max_range)
        a = self.start - (x + lidar.offset * c, y + lidar.offset * s)  # vertices from the sensor
        bearing = np.arctan2(a[:, 1], a[:, 0])  # of every vertex: a segment's ends share them
        bearing -= yaw
        keep = np.einsum("ij,ij->i", a, self.normal) > 0.0  # road side towards the sensor
        keep &= np.einsum("ij,ij->i", a, a) < self._reach2
        seg = np.flatnonzero(keep)
        bearing_a = (bearing[seg] + math.pi) % TWO_PI - math.pi
        sweep = (bearing[self.end[seg]] - bearing_a + math.pi) % TWO_PI - math.pi  # < pi
        low = np.where(sweep >= 0.0, bearing_a, bearing_a + sweep)
        high = low + np.abs(sweep)
        # An arc across the back (bearing +-pi) continues on the other side: a second interval.
        over, under = high > math.pi, low < -math.pi
        if over.any() or under.any():
            low = np.concatenate([low, low[over] - TWO_PI, low[under] + TWO_PI])
            high = np.concatenate([high, high[over] - TWO_PI, high[under] + TWO_PI])
            seg = np.concatenate([seg, seg[over], seg[under]])
        tol = self.beam_tolerance
        first = np.maximum(np.ceil((low + half) / inc - tol).astype(np.int64), 0)
        last = np.minimum(np.floor((high + half) / inc + tol).astype(np.int64), beams - 1)
        span = np.maximum(last - first + 1, 0)
        total = int(span.sum())
        if not total:
            return out
        # One (beam, segment) pair per beam a segment covers, segment by segment.
        ax, ay, ex, ey = a[seg, 0], a[seg, 1], self.edge[seg, 0], self.edge[seg, 1]
        ax, ay, ex, ey, a_cross_e = np.repeat(
            np.stack([ax, ay, ex, ey, ax * ey - ay * ex]), span, axis=1
        )
        beam = np.repeat(first - np.cumsum(span) + span, span) + np.arange(total)
        dx = (c * self._cos - s * self._sin)[beam]  # beam directions in the world frame
        dy = (s * self._cos + c * self._sin)[beam]
        den = dx * ey - dy * ex  # beam t d meets segment a + w e where t d - w e = a
        with np.errstate(divide="ignore", invalid="ignore"):
            t = a_cross_e / den
            w = (ax * dy - ay * dx) / den
        hit = (t > 0.0) & (w >= -self.overhang) & (w <= 1.0 + self.overhang)
        np.minimum.at(out, beam[hit], t[hit])
        return out
