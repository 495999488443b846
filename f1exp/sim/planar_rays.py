"""An exact 2-D LiDAR over the wall polylines, in numpy: the fast option of sim=single_track.

Walls are vertical and beams horizontal, so a beam's range is where it first crosses a wall
polyline in the plane: the same road-side faces the shared MuJoCo ray scene is built from
(f1exp.sim.scene; parity with mj_multiRay in tests/sim/test_parity.py). Per scan:

1. keep the segments whose road side faces the sensor (a beam from the road meets a wall's road
   side first) and that may come within max_range;
2. each segment covers the beams between its end points' bearings (a beam through a vertex is
   tested against both segments there): every (beam, segment) pair is intersected exactly and
   each beam keeps its nearest hit.

One pass: a near/far split as in f1exp.sim.raycast costs more here than it saves (measured
with an earlier version: oval 204 us one pass against 309 us in two). Per 1080-beam scan on the
2-core machine (experiments/bench_sim.py): oval 0.13 ms, Spielberg 0.32 ms, against 0.55 and
1.05 ms for the two-pass mj_multiRay of sim=mujoco. The cost is numpy's per-call overhead
(about 50 array operations per scan, on a few hundred segments and about 1.5 pairs per beam).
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

    A segment is tried only on the beams whose bearings lie between its end points' bearings,
    widened by `beam_tolerance` beam spacings so that a beam aimed exactly at a vertex (whose
    bearing may round to either side of it) is tried on both segments there; before the
    widening such beams could read past the wall. The widening reaches 1e-6 x 4.4 mrad beyond a
    vertex for the default LiDAR: a hit on the segment's extension that far out is within
    nanometres of the vertex unless the beam grazes the wall.
    """

    def __init__(
        self, walls: Sequence[np.ndarray], lidar: LidarSensor, beam_tolerance: float = 1e-6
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
        # a segment starting farther than max_range + its length is out of range; when the
        # whole scene fits within max_range from anywhere, skip the test
        self._reach2 = (lidar.max_range + np.hypot(self.edge[:, 0], self.edge[:, 1])) ** 2
        extent = self.start.max(axis=0) - self.start.min(axis=0)
        self._all_in_reach = float(np.hypot(*extent)) < lidar.max_range
        self.lidar = lidar
        self.beam_tolerance = float(beam_tolerance)
        self._inv_inc = 1.0 / lidar.angle_increment
        angles = lidar.angles()
        self._cos, self._sin = np.cos(angles), np.sin(angles)  # beam directions, sensor frame

    def cast(self, pose: np.ndarray) -> np.ndarray:
        x, y, yaw = (float(v) for v in pose)
        c, s = math.cos(yaw), math.sin(yaw)
        lidar, beams = self.lidar, self.lidar.beams
        out = np.full(beams, lidar.max_range)
        a = self.start - (x + lidar.offset * c, y + lidar.offset * s)  # vertices from the sensor
        keep = np.einsum("ij,ij->i", a, self.normal) > 0.0  # road side towards the sensor
        if not self._all_in_reach:
            keep &= np.einsum("ij,ij->i", a, a) < self._reach2
        ax, ay = a[:, 0], a[:, 1]
        # every vertex's bearing from the heading (a segment's ends share them), in (-pi, pi]
        bearing = np.arctan2(ay * c - ax * s, ax * c + ay * s)
        seg = np.flatnonzero(keep)
        bearing_a = bearing[seg]
        sweep = (bearing[self.end[seg]] - bearing_a + math.pi) % TWO_PI - math.pi  # < pi
        low = np.where(sweep >= 0.0, bearing_a, bearing_a + sweep)
        high = low + np.abs(sweep)
        # An arc across the back (bearing +-pi) continues on the other side: a second interval.
        over, under = high > math.pi, low < -math.pi
        if over.any() or under.any():
            low = np.concatenate([low, low[over] - TWO_PI, low[under] + TWO_PI])
            high = np.concatenate([high, high[over] - TWO_PI, high[under] + TWO_PI])
            seg = np.concatenate([seg, seg[over], seg[under]])
        shift = 0.5 * lidar.fov * self._inv_inc  # beam i sits at bearing (i - shift) * increment
        first = np.ceil(low * self._inv_inc + (shift - self.beam_tolerance)).astype(np.int64)
        last = np.floor(high * self._inv_inc + (shift + self.beam_tolerance)).astype(np.int64)
        np.maximum(first, 0, out=first)
        np.minimum(last, beams - 1, out=last)
        span = np.maximum(last - first + 1, 0)
        total = int(span.sum())
        if not total:
            return out
        # One (beam, segment) pair per beam a segment covers, segment by segment. Beam t d meets
        # segment a + w e at t = (a x e) / (d x e); with e in the sensor frame d is the beam's own
        # (cos, sin). The cross product a x e does not depend on the frame.
        ex, ey = self.edge[seg, 0], self.edge[seg, 1]
        ax, ay = ax[seg], ay[seg]
        ex_s, ey_s, a_cross_e = np.repeat(
            np.stack([ex * c + ey * s, ey * c - ex * s, ax * ey - ay * ex]), span, axis=1
        )
        beam = np.repeat(first - np.cumsum(span) + span, span) + np.arange(total)
        with np.errstate(divide="ignore", invalid="ignore"):  # a beam along a segment: no hit
            t = a_cross_e / (self._cos[beam] * ey_s - self._sin[beam] * ex_s)
        np.minimum.at(out, beam, np.where(t > 0.0, t, np.inf))
        return out
