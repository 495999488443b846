"""An exact 2-D LiDAR over the wall polylines, compiled with numba: the default caster of
sim=mujoco and sim=single_track (`sim.lidar_caster=planar`, f1exp.sim.lidar_casters).

Walls are vertical and beams horizontal, so a beam's range is where it first crosses a wall
polyline in the plane: the same road-side faces the shared MuJoCo ray scene is built from
(f1exp.sim.scene; parity with mj_multiRay in tests/sim/test_parity.py). Per scan:

1. the segments are taken in chunks of consecutive ones (about sqrt(segments) each: the chunk
   tests and the segment tests of the chunks that survive them balance), nearest chunk first
   (by the distance to its bounding circle); a chunk is skipped when every beam that could
   reach its circle already has a nearer hit (nothing in it can lower those), or when the
   circle lies beyond max_range;
2. within a chunk, the segments whose road side faces away from the sensor (a beam from the
   road meets a wall's road side first) and those that cannot come within max_range are
   skipped;
3. a segment covers the beams between its end points' bearings (a beam through a vertex is
   tested against both segments there): each such beam is intersected with it exactly and
   keeps its nearest hit.

The skipping changes no range: a beam keeps the minimum of its hits, whichever order they come
in, and a skipped segment's hits would all be farther than the beam's hit already found (up
to the rounding of a beam that grazes a segment edge-on, within 1e-9 m of the chunk's circle:
the circles are widened by that much). tests/sim/test_planar_rays.py checks the scans equal,
bit for bit, those of the plain loop over every segment.

The loop is compiled (numba, as f1tenth_gym compiles its scan). Per 1080-beam scan inside the
kernel, on the 2-core machine (shared, so slower than alone): 14 us on Spielberg (2,724 wall
segments in 54 chunks) against 39 us for the plain loop over every segment it replaced, and
10 us against 24 us on the oval. Before the compiled loop, the same algorithm in numpy took
0.32 ms on Spielberg (the per-call overhead of about 50 array operations), and the two-pass
mj_multiRay (`sim.lidar_caster=mujoco`) 0.71 ms.
Other cars' bodies: `lower_to_boxes` lowers a scan to its hits on boxes (a fleet's footprints,
vertical as the walls), exact in 2-D; `PlanarRayCaster.cast_many` casts every car of a fleet,
walls then the other cars' boxes, in one compiled call.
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
# m by which a chunk's bounding circle is widened: far above the rounding of the geometry (about
# 1e-14 m at 100 m), so every hit of a segment in the chunk computes at least this far out.
_CIRCLE_SLACK = 1e-9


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
        start = np.vstack(polys)
        first_vertex = np.cumsum([0] + [len(p) for p in polys[:-1]])
        # segment k runs from vertex k to vertex end[k] (the next one of the same polyline)
        self.end = np.concatenate(
            [f + (np.arange(len(p)) + 1) % len(p) for f, p in zip(first_vertex, polys, strict=True)]
        ).astype(np.int64)
        edge = start[self.end] - start
        # a segment starting farther than max_range + its length is out of range; when the
        # whole scene fits within max_range from anywhere, none is (infinite reach)
        reach2 = (lidar.max_range + np.hypot(edge[:, 0], edge[:, 1])) ** 2
        extent = start.max(axis=0) - start.min(axis=0)
        if float(np.hypot(*extent)) < lidar.max_range:
            reach2[:] = np.inf
        # Per segment: start x, y, road-away normal x, y, squared reach.
        normal = np.vstack(away_from_road(polys))
        self.segments = np.ascontiguousarray(np.column_stack([start, normal, reach2]))
        self.bounds, self.circles = _chunks(start, self.end, [len(p) for p in polys])
        self.lidar = lidar
        self.beam_tolerance = float(beam_tolerance)
        angles = lidar.angles()
        self._dirs = np.stack([np.cos(angles), np.sin(angles)])  # beam directions, sensor frame
        # beam i sits at bearing (i - shift) * increment from the heading
        self._inv_inc = 1.0 / lidar.angle_increment
        self._shift = 0.5 * lidar.fov * self._inv_inc

    def cast(self, pose: np.ndarray) -> np.ndarray:
        x, y, yaw = pose
        x, y, yaw = float(x), float(y), float(yaw)
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(yaw)):
            raise ValueError(f"LiDAR pose must be finite, got {pose!r}")
        c, s = math.cos(yaw), math.sin(yaw)
        lidar = self.lidar
        out = np.full(lidar.beams, lidar.max_range)
        _cast(
            self.segments, self.end, self.bounds, self.circles, self._dirs,
            x + lidar.offset * c, y + lidar.offset * s, c, s,
            self._inv_inc, self._shift, self.beam_tolerance, lidar.max_range, out,
        )  # fmt: skip
        return out

    def cast_many(
        self, poses: np.ndarray, boxes: np.ndarray | None = None, body: tuple | None = None
    ) -> np.ndarray:
        """(cars, beams): car i's scan from base_link poses[i] over the walls and every box of
        `boxes` (cars, 4, 2: the cars' bodies) but its own, in one compiled call (a fleet's
        scans: the per-call cost of a scan and of its lowering, once for all cars). Or, for
        `body` = (half length, half width, centre ahead of base_link), the boxes of that body
        at the poses, made in the same call."""
        poses = np.ascontiguousarray(poses, dtype=np.float64).reshape(-1, 3)
        lidar = self.lidar
        out = np.empty((len(poses), lidar.beams))
        if boxes is None:
            if body is None:
                raise ValueError("cast_many needs the cars' boxes or their body's numbers")
            boxes, make = _NO_BOXES, tuple(float(v) for v in body)
        else:
            boxes, make = np.ascontiguousarray(boxes, dtype=np.float64), (0.0, 0.0, 0.0)
        finite = _cast_many(
            self.segments, self.end, self.bounds, self.circles, self._dirs,
            -0.5 * lidar.fov, lidar.angle_increment, poses,
            lidar.offset, self._inv_inc, self._shift, self.beam_tolerance, lidar.max_range,
            boxes, *make, out,
        )  # fmt: skip
        if not finite:
            raise ValueError(f"LiDAR poses must be finite, got {poses!r}")
        return out


def _chunks(start: np.ndarray, end: np.ndarray, sizes: list[int]):
    """(bounds, circles): chunk q holds segments bounds[q] to bounds[q + 1] - 1, about
    sqrt(segments) consecutive ones of one polyline; circles[q] = (centre x, y, radius) holds
    all their end points, widened by _CIRCLE_SLACK."""
    per_chunk = max(1, round(math.sqrt(len(start))))
    offsets = np.cumsum([0, *sizes])
    bounds = np.unique(
        np.concatenate(
            [
                np.append(np.arange(a, b, per_chunk), b)
                for a, b in zip(offsets[:-1], offsets[1:], strict=True)
            ]
        )
    )
    circles = []
    for a, b in zip(bounds[:-1], bounds[1:], strict=True):
        points = np.vstack([start[a:b], start[end[a:b]]])
        centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
        radius = np.hypot(*(points - centre).T).max() + _CIRCLE_SLACK
        circles.append([*centre, radius])
    return bounds.astype(np.int64), np.array(circles)


@numba.njit(cache=True, error_model="numpy")
def _wrap_pi(x):
    """(x + pi) % 2 pi - pi, as Python's float modulo gives it, without its fmod (a fifth of
    the scan) for x in [-2 pi, 2 pi): there fmod is exact and a subtraction of 2 pi too."""
    y = x + math.pi
    if 0.0 <= y < TWO_PI:
        return y - math.pi
    if TWO_PI <= y < 2.0 * TWO_PI:
        return (y - TWO_PI) - math.pi
    if -TWO_PI <= y < 0.0:
        return (y + TWO_PI) - math.pi
    return y % TWO_PI - math.pi


@numba.njit(cache=True, error_model="numpy")
def _occluded(cx, cy, near, radius, c, s, inv_inc, shift, out):
    """Whether every beam that may reach the circle (centre cx, cy from the sensor at distance
    near + radius, beyond it) already has a hit nearer than `near`. One beam spacing of margin
    each side covers the rounding of the circle's bearings."""
    beams = out.shape[0]
    centre = math.atan2(cy * c - cx * s, cx * c + cy * s)
    half = math.asin(radius / (near + radius))
    for wrap in (0.0, -TWO_PI, TWO_PI):
        first = max(int(math.ceil((centre - half + wrap) * inv_inc + shift)) - 1, 0)
        last = min(int(math.floor((centre + half + wrap) * inv_inc + shift)) + 1, beams - 1)
        for i in range(first, last + 1):
            if out[i] >= near:
                return False
    return True


@numba.njit(cache=True, error_model="numpy")
def _cast(segments, end, bounds, circles, dirs, px, py, c, s, inv_inc, shift, tolerance,
          max_range, out):  # fmt: skip
    """Lower `out` (initialised to max_range) to each beam's nearest wall hit from (px, py)."""
    beams = out.shape[0]
    chunks = circles.shape[0]
    near = np.empty(chunks)
    for q in range(chunks):
        near[q] = math.hypot(circles[q, 0] - px, circles[q, 1] - py) - circles[q, 2]
    for q in np.argsort(near):
        if near[q] >= max_range:
            break  # this chunk and all after it lie beyond every beam's reach
        cx, cy = circles[q, 0] - px, circles[q, 1] - py
        if near[q] > 0.0 and _occluded(cx, cy, near[q], circles[q, 2], c, s, inv_inc, shift, out):
            continue
        shared, shared_bearing = -1, 0.0  # the last segment's end vertex and its bearing
        for k in range(bounds[q], bounds[q + 1]):
            ax, ay = segments[k, 0] - px, segments[k, 1] - py  # segment start from the sensor
            if (
                ax * segments[k, 2] + ay * segments[k, 3] <= 0.0
                or ax * ax + ay * ay >= segments[k, 4]
            ):
                continue  # road side away from the sensor, or out of range
            j = end[k]
            bx, by = segments[j, 0] - px, segments[j, 1] - py
            # Bearings from the heading, computed from the vertex itself so that the two
            # segments sharing a vertex see the same value there (and the second reuses it).
            if k == shared:
                bearing_a = shared_bearing
            else:
                bearing_a = math.atan2(ay * c - ax * s, ax * c + ay * s)
            bearing_b = math.atan2(by * c - bx * s, bx * c + by * s)
            shared, shared_bearing = j, bearing_b
            sweep = _wrap_pi(bearing_b - bearing_a)  # the short way, < pi
            low = bearing_a if sweep >= 0.0 else bearing_a + sweep
            high = low + abs(sweep)
            # Beam t d meets segment a + w e at t = (a x e) / (d x e); d x e is taken in the
            # sensor frame, where d is the beam's own (cos, sin). a x e does not depend on the
            # frame.
            ex, ey = bx - ax, by - ay
            ex_s, ey_s = ex * c + ey * s, ey * c - ex * s
            a_cross_e = ax * ey - ay * ex
            # An arc across the back (bearing +-pi) continues on the other side: up to 3 pieces.
            for wrap in (0.0, -TWO_PI, TWO_PI):
                first = max(int(math.ceil((low + wrap) * inv_inc + (shift - tolerance))), 0)
                last = min(int(math.floor((high + wrap) * inv_inc + (shift + tolerance))),
                           beams - 1)  # fmt: skip
                for i in range(first, last + 1):
                    t = a_cross_e / (dirs[0, i] * ey_s - dirs[1, i] * ex_s)  # inf / nan along it
                    if t > 0.0 and t < out[i]:
                        out[i] = t


@numba.njit(cache=True, error_model="numpy")
def lower_to_boxes(out, dirs, a0, inc, yaw, px, py, corners, skip):
    """Lower the scan `out` (beam i at bearing a0 + i inc from the heading, direction
    dirs[:, i] in the sensor frame) from (px, py), heading yaw, to its hits on the boxes
    `corners` (k, 4, 2, corners in order round the edge; vertical, as the walls), all but box
    `skip` (the scanning car's own; -1: none). In the sensor frame each beam t d, t > 0, meets
    an edge a + w e, 0 <= w <= 1, at t = (a x e) / (d x e). Only the beams whose bearing falls
    in the box's angular extent seen from the sensor are tried (an index window: a few dozen
    of the 1080 for a car ahead), and from outside a box only its edges that face the sensor
    (a beam enters a convex box through one of those first)."""
    n = out.shape[0]
    reach = out.max()
    c, s = math.cos(yaw), math.sin(yaw)
    q = np.empty((4, 2))  # the box's corners in the sensor frame
    for r in range(corners.shape[0]):
        if r == skip:
            continue
        for k in range(4):
            wx, wy = corners[r, k, 0] - px, corners[r, k, 1] - py
            q[k, 0], q[k, 1] = c * wx + s * wy, c * wy - s * wx
        # Skip a box beyond every beam's current reach (its bounding circle).
        cx = 0.25 * (q[0, 0] + q[1, 0] + q[2, 0] + q[3, 0])
        cy = 0.25 * (q[0, 1] + q[1, 1] + q[2, 1] + q[3, 1])
        radius = math.hypot(q[0, 0] - cx, q[0, 1] - cy)
        distance = math.hypot(cx, cy)
        if distance - radius >= reach:
            continue
        # The corners' bearings about the centre's (wrapped): the extent is under pi wide
        # from outside the box; from inside its circle, every beam and every edge.
        centre, lo, hi, turns, outside = 0.0, -math.pi, math.pi, 0, False
        if distance > radius:
            centre, lo, hi, turns, outside = math.atan2(cy, cx), 0.0, 0.0, 1, True
            for k in range(4):
                d = math.atan2(q[k, 1], q[k, 0]) - centre
                d = (d + math.pi) % (2.0 * math.pi) - math.pi
                lo, hi = min(lo, d), max(hi, d)
        # +1 counter-clockwise, -1 clockwise: the inner side of every edge
        turn = (
            1.0
            if (q[1, 0] - q[0, 0]) * (q[2, 1] - q[1, 1])
            >= (q[1, 1] - q[0, 1]) * (q[2, 0] - q[1, 0])
            else -1.0
        )
        for k in range(4):
            ax, ay = q[k, 0], q[k, 1]
            ex, ey = q[(k + 1) % 4, 0] - ax, q[(k + 1) % 4, 1] - ay
            a_cross_e = ax * ey - ay * ex  # > 0: the sensor left of the edge
            if outside and turn * a_cross_e >= 0.0:
                continue  # the sensor on the edge's inner side: it faces away
            for m in range(-turns, turns + 1):
                shift = 2.0 * math.pi * m
                i0 = max(0, int(math.floor((centre + shift + lo - a0) / inc)))
                i1 = min(n - 1, int(math.ceil((centre + shift + hi - a0) / inc)))
                for i in range(i0, i1 + 1):
                    dx, dy = dirs[0, i], dirs[1, i]
                    d_cross_e = dx * ey - dy * ex
                    if d_cross_e == 0.0:
                        continue  # along the edge: the neighbouring edges meet the beam
                    t = a_cross_e / d_cross_e
                    w = (ax * dy - ay * dx) / d_cross_e
                    if 0.0 < t < out[i] and 0.0 <= w <= 1.0:
                        out[i] = t


_NO_BOXES = np.empty((0, 4, 2))  # cast_many's boxes, made in the call from the body's numbers


@numba.njit(cache=True)
def box_corners(poses, hl, hw, ahead):
    """World corners (cars, 4, 2), counter-clockwise, of a hl x hw half-size box centred `ahead`
    of each base_link pose [x, y, yaw] (poses: (cars, >= 3)): the cars' footprints. Compiled:
    numpy's per-call cost on a few cars is ten times the arithmetic."""
    out = np.empty((poses.shape[0], 4, 2))
    local = ((-hl, -hw), (hl, -hw), (hl, hw), (-hl, hw))
    for i in range(poses.shape[0]):
        c, s = math.cos(poses[i, 2]), math.sin(poses[i, 2])
        for k in range(4):
            lx, ly = local[k][0] + ahead, local[k][1]
            out[i, k, 0] = poses[i, 0] + c * lx - s * ly
            out[i, k, 1] = poses[i, 1] + s * lx + c * ly
    return out


@numba.njit(cache=True, error_model="numpy")
def _cast_many(segments, end, bounds, circles, dirs, a0, inc, poses, offset, inv_inc, shift,
               tolerance, max_range, boxes, hl, hw, ahead, out):  # fmt: skip
    """out[i]: the scan from poses[i] over the walls, then over every box but boxes[i] (none
    given: the hl x hw boxes `ahead` of the poses); False (and nothing cast) where a pose is not
    finite."""
    for i in range(poses.shape[0]):
        for k in range(3):
            if not math.isfinite(poses[i, k]):
                return False
    if boxes.shape[0] == 0 and hl > 0.0:
        boxes = box_corners(poses, hl, hw, ahead)
    out[:] = max_range
    for i in range(poses.shape[0]):
        yaw = poses[i, 2]
        c, s = math.cos(yaw), math.sin(yaw)
        px, py = poses[i, 0] + offset * c, poses[i, 1] + offset * s
        _cast(segments, end, bounds, circles, dirs, px, py, c, s, inv_inc, shift, tolerance,
              max_range, out[i])  # fmt: skip
        if boxes.shape[0]:
            lower_to_boxes(out[i], dirs, a0, inc, yaw, px, py, boxes, i)
    return True
