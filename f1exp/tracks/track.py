"""A closed race track: centerline, half-widths, walls, and the Frenet frame along it.

Coordinates along the track are (s, lateral): s is arc length along the centerline polyline from
vertex 0 in the driving direction, lateral the signed distance from it (> 0 = left). `project`
finds the nearest point of the centerline polyline, so s and lateral are exact for that
polyline. The heading it reports is interpolated linearly in s between segment midpoints, where
it equals the segment's direction: on a sampled circle this is the exact tangent angle, and it
is continuous in s, unlike the piecewise-constant segment direction.
"""

from __future__ import annotations

import bisect
import math

import numpy as np

from f1exp.tracks import geometry
from f1exp.tracks.errors import TrackError
from f1exp.tracks.projection import SegmentSearch
from f1exp.tracks.walls import build_walls


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=np.float64)
    a.setflags(write=False)
    return a


class Track:
    """A closed track built from an (evenly sampled) centerline and per-vertex half-widths.

    centerline: (N, 2) vertices of the closed loop, last != first, in driving order.
    w_left, w_right: (N,) half-widths to the left and right walls, m. Where another part of the
        track is near (a hairpin's legs), the walls narrow them (see walls.build_walls) and the
        attributes hold the narrowed values.
    width_tolerance: allowed fractional shortfall of the wall distance at trimmed corners.
    gap_share: the largest share of the distance to another part of the centerline (along the
        normal) that one side of the road may take.
    min_half_width: the narrowest a side may become that way, m; narrower is a TrackError.
    project_window: arc length each side of a hint that `project(xy, hint=s)` searches, m.
    raceline: the circuit's racing line (tracks.raceline.Raceline), or None where it has none.
    """

    def __init__(
        self,
        name: str,
        centerline: np.ndarray,
        w_left: np.ndarray,
        w_right: np.ndarray,
        width_tolerance: float,
        gap_share: float,
        min_half_width: float,
        project_window: float,
        raceline=None,
    ) -> None:
        self.name = name
        self.raceline = raceline
        c = np.asarray(centerline, dtype=np.float64)
        if c.ndim != 2 or c.shape[1] != 2 or len(c) < 3:
            raise TrackError(f"centerline must be (N >= 3, 2), got shape {c.shape}", name)
        n = len(c)
        try:
            wl = np.broadcast_to(np.asarray(w_left, dtype=np.float64), (n,))
            wr = np.broadcast_to(np.asarray(w_right, dtype=np.float64), (n,))
        except ValueError:
            raise TrackError(
                f"widths must be scalars or ({n},) like the centerline", name
            ) from None
        if not (np.all(np.isfinite(c)) and np.all(np.isfinite(wl)) and np.all(np.isfinite(wr))):
            raise TrackError("centerline and widths must be finite", name)
        for width, side in ((wl, "left"), (wr, "right")):
            if np.any(width <= 0):
                k = int(np.argmax(width <= 0))
                raise TrackError(f"{side} half-width must be > 0, got {width[k]}", name, index=k)
        seg_a, seg_b = geometry.segments(c)
        seg_len = np.hypot(*(seg_b - seg_a).T)
        if np.any(seg_len == 0):
            k = int(np.argmax(seg_len == 0))
            raise TrackError("centerline repeats a vertex (zero-length segment)", name, index=k)
        crossings = geometry.self_intersections(c)
        if len(crossings):
            k = int(crossings[0, 0])
            raise TrackError(
                f"the centerline crosses itself near ({c[k, 0]:.2f}, {c[k, 1]:.2f})", name, index=k
            )
        if project_window <= 0:
            raise TrackError(f"project_window must be > 0, got {project_window}", name)
        if not 0 < gap_share < 0.5:
            raise TrackError(f"gap_share must be in (0, 0.5), got {gap_share}", name)
        if not 0 <= width_tolerance < 1:
            raise TrackError(f"width_tolerance must be in [0, 1), got {width_tolerance}", name)
        try:
            left, right, wl, wr = build_walls(c, wl, wr, width_tolerance, gap_share, min_half_width)
        except TrackError as err:
            raise TrackError(err.reason, name, index=err.index) from None

        self.centerline = _readonly(c)
        self.w_left, self.w_right = _readonly(wl), _readonly(wr)
        self.left_wall, self.right_wall = _readonly(left), _readonly(right)
        cum = geometry.cumulative_length(c)
        self.s = _readonly(cum[:-1])
        self.length = float(cum[-1])
        self._seg_a, self._seg_d, self._seg_len = seg_a, seg_b - seg_a, seg_len
        self._seg_heading = np.arctan2(self._seg_d[:, 1], self._seg_d[:, 0])
        # Heading change from each segment's midpoint to the next one's, and the arc between them.
        self._turn = geometry.wrap_angle(np.roll(self._seg_heading, -1) - self._seg_heading)
        self._mid_gap = 0.5 * (seg_len + np.roll(seg_len, -1))
        self._search = SegmentSearch(c, int(np.ceil(project_window / np.min(seg_len))))
        # Plain lists for the single-point path: indexing them is cheaper than numpy scalars.
        self._lists = tuple(
            a.tolist() for a in (self.s, seg_len, self._seg_heading, self._turn, self._mid_gap)
        )
        self._width_lists = (self.w_left.tolist(), self.w_right.tolist())

    # ----------------------------------------------------------------- Frenet frame
    def _heading(self, k: np.ndarray, t: np.ndarray) -> np.ndarray:
        """Interpolated centerline heading at parameter t of segment k."""
        ahead = t >= 0.5
        base = np.where(ahead, k, k - 1) % len(self._seg_len)
        frac = (
            (t - 0.5) * self._seg_len[k] + np.where(ahead, 0.0, self._mid_gap[base])
        ) / self._mid_gap[base]
        return geometry.wrap_angle(self._seg_heading[base] + frac * self._turn[base])

    def _heading_one(self, k: int, t: float) -> float:
        """`_heading` for one point, in plain floats."""
        _, seg_len, seg_heading, turn, mid_gap = self._lists
        if t >= 0.5:
            base, frac = k, (t - 0.5) * seg_len[k] / mid_gap[k]
        else:
            base = k - 1 if k > 0 else len(seg_len) - 1
            frac = ((t - 0.5) * seg_len[k] + mid_gap[base]) / mid_gap[base]
        return (seg_heading[base] + frac * turn[base] + math.pi) % (2 * math.pi) - math.pi

    def _locate(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Segment index and parameter t of arc length s (any real, wrapped onto the lap)."""
        s = np.mod(np.asarray(s, dtype=np.float64), self.length)
        k = np.clip(np.searchsorted(self.s, s, side="right") - 1, 0, len(self.s) - 1)
        return k, np.clip((s - self.s[k]) / self._seg_len[k], 0.0, 1.0)

    def project(self, xy: np.ndarray, hint: np.ndarray | float | None = None):
        """(s, lateral, heading) of the nearest centerline point, each shaped like xy[..., 0].

        s in [0, length), lateral > 0 left of the centerline, heading the interpolated
        centerline tangent angle at s in [-pi, pi). With `hint` (an arc length per point, e.g.
        the previous step's s) only segments within project_window of it are searched, which
        is faster and keeps a car on its own stretch of road where two stretches come close;
        points whose local minimum lies on the window's edge fall back to the global search.
        A single point (xy of shape (2,), scalar hint) takes a faster path and returns floats.
        """
        q = np.asarray(xy, dtype=np.float64)
        if q.shape == (2,) and np.ndim(hint) == 0:
            x, y = q.tolist()
            return self.project_point(x, y, hint)
        shape = q.shape[:-1]
        q = q.reshape(-1, 2)
        if hint is not None:
            hint = np.broadcast_to(self._locate(np.asarray(hint).reshape(-1))[0], (len(q),))
        k, t, lateral = self._search.batch(q, hint)
        s = np.mod(self.s[k] + t * self._seg_len[k], self.length)
        heading = self._heading(k, t)
        return s.reshape(shape), lateral.reshape(shape), heading.reshape(shape)

    def project_point(self, x: float, y: float, hint: float | None = None):
        """`project` of one point (x, y) with an optional scalar hint: plain floats in and out,
        the env's once-per-step path."""
        s_list, seg_len = self._lists[0], self._lists[1]
        k_hint = None
        if hint is not None:
            k_hint = bisect.bisect_right(s_list, float(hint) % self.length) - 1
        k, t, lateral = self._search.point(x, y, k_hint)
        s = (s_list[k] + t * seg_len[k]) % self.length
        return s, lateral, self._heading_one(k, t)

    def pose_at(self, s: np.ndarray | float, lateral: np.ndarray | float = 0.0) -> np.ndarray:
        """[x, y, yaw] at arc length s, `lateral` metres left of the centerline, facing along it.

        The point is offset along the normal of the segment holding s, so `project` returns
        (s, lateral) again wherever that segment stays the nearest one.
        """
        k, t = self._locate(s)
        d = self._seg_d[k]
        normal = np.stack([-d[..., 1], d[..., 0]], axis=-1) / self._seg_len[k][..., None]
        xy = self._seg_a[k] + t[..., None] * d + np.asarray(lateral)[..., None] * normal
        return np.concatenate([xy, self._heading(k, t)[..., None]], axis=-1)

    # ----------------------------------------------------------------- progress
    def progress(self, s: np.ndarray | float) -> np.ndarray:
        """Fraction of the lap in [0, 1) at arc length s (any real: wraps around)."""
        return (np.mod(np.asarray(s, dtype=np.float64), self.length) / self.length)[()]

    def delta_progress(self, s0: np.ndarray | float, s1: np.ndarray | float) -> np.ndarray:
        """Signed lap fraction driven from s0 to s1 in [-0.5, 0.5): the shorter way round.

        Crossing the start line forwards (s0 near length, s1 near 0) gives a small positive
        value, backwards a small negative one.
        """
        ds = np.asarray(s1, dtype=np.float64) - np.asarray(s0, dtype=np.float64)
        half = 0.5 * self.length
        return ((np.mod(ds + half, self.length) - half) / self.length)[()]

    # ----------------------------------------------------------------- road extent
    def lateral_limits(self, s: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
        """Nominal (left, right) half-widths at arc length s, interpolated between vertices.

        A scalar s takes a plain-float path (the env asks once per step) and returns floats."""
        if type(s) is float or np.ndim(s) == 0:  # the type test first: np.ndim costs more
            s_list, seg_len = self._lists[0], self._lists[1]
            s = float(s) % self.length
            k = min(max(bisect.bisect_right(s_list, s) - 1, 0), len(s_list) - 1)
            t = min(max((s - s_list[k]) / seg_len[k], 0.0), 1.0)
            nxt = (k + 1) % len(s_list)
            left, right = self._width_lists
            return (1 - t) * left[k] + t * left[nxt], (1 - t) * right[k] + t * right[nxt]
        k, t = self._locate(s)
        nxt = (k + 1) % len(self.s)
        wl = (1 - t) * self.w_left[k] + t * self.w_left[nxt]
        wr = (1 - t) * self.w_right[k] + t * self.w_right[nxt]
        return wl[()], wr[()]

    def contains(self, xy: np.ndarray) -> np.ndarray:
        """Whether each point lies on the road: between the two walls."""
        if geometry.signed_area(self.centerline) > 0:
            outer, inner = self.right_wall, self.left_wall
        else:
            outer, inner = self.left_wall, self.right_wall
        inside = geometry.point_in_polygon(xy, outer) & ~geometry.point_in_polygon(xy, inner)
        return inside[()]

    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) over both walls."""
        both = np.vstack([self.left_wall, self.right_wall])
        (xmin, ymin), (xmax, ymax) = both.min(axis=0), both.max(axis=0)
        return float(xmin), float(ymin), float(xmax), float(ymax)

    def __repr__(self) -> str:
        return (
            f"Track({self.name!r}, {len(self.s)} points, length {self.length:.1f} m, "
            f"bounds {tuple(round(b, 1) for b in self.bounds())})"
        )
