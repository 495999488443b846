"""An exact 2-D LiDAR over the wall polylines, compiled with numba: the default caster of
sim=mujoco and sim=single_track (`sim.lidar_caster=planar`, f1exp.sim.lidar_casters).

Walls are vertical and beams horizontal, so a beam's range is where it first crosses a wall
polyline in the plane: the same road-side faces the shared MuJoCo ray scene is built from
(f1exp.sim.scene; parity with mj_multiRay in tests/sim/test_parity.py). Per scan, segment by
segment:

1. skip the segments whose road side faces away from the sensor (a beam from the road meets a
   wall's road side first) and those that cannot come within max_range;
2. a segment covers the beams between its end points' bearings (a beam through a vertex is
   tested against both segments there): each such beam is intersected with it exactly and keeps
   its nearest hit.

The loop is compiled (numba, as f1tenth_gym compiles its scan): per 1080-beam scan on the
2-core machine (experiments/bench_sim.py) 0.028 ms on the oval and 0.044 ms on Spielberg,
against 0.13 and 0.32 ms for the same algorithm in numpy (whose cost was the per-call overhead
of about 50 array operations) and 0.52 / 0.71 ms for the two-pass mj_multiRay
(`sim.lidar_caster=mujoco`).
The compiled code is cached beside this file (numba `cache=True`): the first scan on a fresh
checkout compiles for about 2 s, later processes load it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numba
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
        self.start = np.ascontiguousarray(np.vstack(polys), dtype=np.float64)
        self.normal = np.ascontiguousarray(np.vstack(away_from_road(polys)), dtype=np.float64)
        first_vertex = np.cumsum([0] + [len(p) for p in polys[:-1]])
        # segment k runs from vertex k to vertex end[k] (the next one of the same polyline)
        self.end = np.concatenate(
            [f + (np.arange(len(p)) + 1) % len(p) for f, p in zip(first_vertex, polys, strict=True)]
        ).astype(np.int64)
        edge = self.start[self.end] - self.start
        # a segment starting farther than max_range + its length is out of range; when the
        # whole scene fits within max_range from anywhere, none is (infinite reach)
        self._reach2 = (lidar.max_range + np.hypot(edge[:, 0], edge[:, 1])) ** 2
        extent = self.start.max(axis=0) - self.start.min(axis=0)
        if float(np.hypot(*extent)) < lidar.max_range:
            self._reach2[:] = np.inf
        self.lidar = lidar
        self.beam_tolerance = float(beam_tolerance)
        angles = lidar.angles()
        self._cos, self._sin = np.cos(angles), np.sin(angles)  # beam directions, sensor frame
        # beam i sits at bearing (i - shift) * increment from the heading
        self._inv_inc = 1.0 / lidar.angle_increment
        self._shift = 0.5 * lidar.fov * self._inv_inc

    def cast(self, pose: np.ndarray) -> np.ndarray:
        x, y, yaw = (float(v) for v in pose)
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(yaw)):
            raise ValueError(f"LiDAR pose must be finite, got {pose!r}")
        c, s = math.cos(yaw), math.sin(yaw)
        out = np.full(self.lidar.beams, self.lidar.max_range)
        offset = self.lidar.offset
        _cast(
            self.start, self.end, self.normal, self._reach2,
            x + offset * c, y + offset * s, c, s,
            self._cos, self._sin, self._inv_inc, self._shift, self.beam_tolerance, out,
        )  # fmt: skip
        return out


@numba.njit(cache=True, error_model="numpy")
def _cast(start, end, normal, reach2, px, py, c, s, cos_b, sin_b, inv_inc, shift,
          tolerance, out):  # fmt: skip
    """Lower `out` (initialised to max_range) to each beam's nearest wall hit from (px, py)."""
    beams = out.shape[0]
    for k in range(start.shape[0]):
        ax, ay = start[k, 0] - px, start[k, 1] - py  # segment start from the sensor
        if ax * normal[k, 0] + ay * normal[k, 1] <= 0.0 or ax * ax + ay * ay >= reach2[k]:
            continue  # road side away from the sensor, or out of range
        j = end[k]
        bx, by = start[j, 0] - px, start[j, 1] - py
        # Bearings from the heading, computed from the vertex itself so that the two segments
        # sharing a vertex see the same value there.
        bearing_a = math.atan2(ay * c - ax * s, ax * c + ay * s)
        bearing_b = math.atan2(by * c - bx * s, bx * c + by * s)
        sweep = (bearing_b - bearing_a + math.pi) % TWO_PI - math.pi  # the short way, < pi
        low = bearing_a if sweep >= 0.0 else bearing_a + sweep
        high = low + abs(sweep)
        # Beam t d meets segment a + w e at t = (a x e) / (d x e); d x e is taken in the sensor
        # frame, where d is the beam's own (cos, sin). a x e does not depend on the frame.
        ex, ey = bx - ax, by - ay
        ex_s, ey_s = ex * c + ey * s, ey * c - ex * s
        a_cross_e = ax * ey - ay * ex
        # An arc across the back (bearing +-pi) continues on the other side: up to 3 pieces.
        for wrap in (0.0, -TWO_PI, TWO_PI):
            first = max(int(math.ceil((low + wrap) * inv_inc + (shift - tolerance))), 0)
            last = min(int(math.floor((high + wrap) * inv_inc + (shift + tolerance))), beams - 1)
            for i in range(first, last + 1):
                t = a_cross_e / (cos_b[i] * ey_s - sin_b[i] * ex_s)  # inf / nan along the wall
                if t > 0.0 and t < out[i]:
                    out[i] = t
