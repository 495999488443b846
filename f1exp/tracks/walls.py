"""Walls of a track: offset curves of the centerline, trimmed where the inner offset folds.

The road is the set of points within the local half-width of the centerline, and its walls are
the boundary of that set. Offsetting each centerline vertex along its normal gives that boundary
wherever the half-width is below the local radius of curvature; at tighter corners the inner
offset folds into a small loop (the swallowtail of an offset curve), and cutting the loop at its
crossing point leaves exactly the boundary of the union of the road's discs. Where two parts of
the track come closer than their widths (the legs of a tight hairpin), that union would merge
them into one open area; instead the sides facing each other are narrowed so that a divider
stays between them, as on a real circuit. The walls are then checked to bound an annulus around
the centerline; any failure raises a TrackError naming the centerline vertex, so that a loader
can point at the line of its file.
"""

from __future__ import annotations

import numpy as np

from f1exp.tracks import geometry
from f1exp.tracks.errors import TrackError


def remove_loops(poly: np.ndarray) -> np.ndarray:
    """Cut every loop out of a closed polyline, innermost first.

    poly is (N, D): columns 0-1 are x, y and any further columns are per-vertex values carried
    along (interpolated at the inserted crossing points). Of the two closed pieces a crossing
    splits the polyline into, the one with fewer vertices is dropped. Each cut removes at least
    one vertex, so this ends after fewer than N passes.
    """
    p = np.asarray(poly, dtype=np.float64)
    while len(p) > 3:
        pairs = geometry.self_intersections(p[:, :2])
        if len(pairs) == 0:
            break
        n = len(p)
        inner = pairs[:, 1] - pairs[:, 0]
        k = int(np.argmin(np.minimum(inner, n - inner)))
        i, j = (int(v) for v in pairs[k])
        a, b = p[i], p[(i + 1) % n]
        c, d = p[j, :2], p[(j + 1) % n, :2]
        t = float(geometry.intersection_parameter(a[:2], b[:2], c, d))
        crossing = a + np.clip(t, 0.0, 1.0) * (b - a)
        if inner[k] <= n - inner[k]:
            p = np.vstack([p[: i + 1], crossing, p[j + 1 :]])
        else:
            p = np.vstack([crossing, p[i + 1 : j + 1]])
    return p


def _nearest_vertex(centerline: np.ndarray, xy: np.ndarray) -> int:
    return int(np.argmin(np.hypot(*(centerline - xy).T)))


def _check_annulus(
    centerline: np.ndarray, left: np.ndarray, right: np.ndarray, width_tolerance: float
) -> None:
    """Raise TrackError unless the walls are simple, apart, on their sides and at their widths."""
    for wall, name in ((left[:, :2], "left"), (right[:, :2], "right")):
        pairs = geometry.self_intersections(wall)
        if len(pairs):
            xy = wall[pairs[0, 0]]
            raise TrackError(
                f"the {name} wall crosses itself near ({xy[0]:.2f}, {xy[1]:.2f})",
                index=_nearest_vertex(centerline, xy),
            )
    pairs = geometry.polylines_cross(left[:, :2], right[:, :2])
    if len(pairs):
        xy = left[pairs[0, 0], :2]
        raise TrackError(
            f"the left and right walls cross near ({xy[0]:.2f}, {xy[1]:.2f}): "
            "two parts of the road overlap",
            index=_nearest_vertex(centerline, xy),
        )
    a, b = geometry.segments(centerline)
    for wall, name, sign in ((left, "left", 1.0), (right, "right", -1.0)):
        # A wall vertex is at most its own half-width from the vertex it was offset from.
        reach = float(np.max(wall[:, 2])) * (1.0 + width_tolerance)
        offset = sign * geometry.nearest_on_segments(wall[:, :2], a, b, within=reach)[2]
        short = np.flatnonzero(offset < (1.0 - width_tolerance) * wall[:, 2])
        if len(short):
            m = short[np.argmin(offset[short] / wall[short, 2])]
            raise TrackError(
                f"the {name} wall near ({wall[m, 0]:.2f}, {wall[m, 1]:.2f}) is {offset[m]:.2f} m "
                f"{'to the ' + name if offset[m] > 0 else 'on the wrong side'} of the "
                f"centerline where the half-width is {wall[m, 2]:.2f} m: another part of the "
                "road is too close, or the corner is too tight to be trimmed",
                index=_nearest_vertex(centerline, wall[m, :2]),
            )
    outer, inner = (right, left) if geometry.signed_area(centerline) > 0 else (left, right)
    between = geometry.point_in_polygon(centerline, outer[:, :2]) & ~geometry.point_in_polygon(
        centerline, inner[:, :2]
    )
    if not np.all(between):
        m = int(np.flatnonzero(~between)[0])
        raise TrackError(
            f"the centerline at ({centerline[m, 0]:.2f}, {centerline[m, 1]:.2f}) is not between "
            "the walls",
            index=m,
        )


def clearance(centerline: np.ndarray, normal: np.ndarray, reach: float) -> np.ndarray:
    """Distance from each vertex along its normal to the next crossing of the centerline.

    normal: (N, 2) unit directions, one per vertex. Returns (N,): the distance, or inf where
    the ray meets no other part of the centerline within `reach` metres. The two segments that
    start and end at the vertex itself are skipped.
    """
    c = np.asarray(centerline, dtype=np.float64)
    a, b = geometry.segments(c)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    n = len(c)
    hit = np.full(n, np.inf)
    for start in range(0, n, geometry.NEAR_BLOCK):
        i = np.arange(start, min(start + geometry.NEAR_BLOCK, n))
        j = geometry.segments_near(c[i], lo, hi, reach)
        u, e = normal[i][:, None, :], (b - a)[j]
        rel = a[j][None, :, :] - c[i][:, None, :]
        denom = u[..., 0] * e[:, 1] - u[..., 1] * e[:, 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (rel[..., 0] * e[:, 1] - rel[..., 1] * e[:, 0]) / denom
            v = (rel[..., 0] * u[..., 1] - rel[..., 1] * u[..., 0]) / denom
        own = (j[None, :] == i[:, None]) | (j[None, :] == (i[:, None] - 1) % n)
        valid = (denom != 0) & (t > 0) & (t <= reach) & (v >= 0) & (v <= 1) & ~own
        hit[i] = np.min(np.where(valid, t, np.inf), axis=1, initial=np.inf)
    return hit


def build_walls(
    centerline: np.ndarray,
    w_left: np.ndarray,
    w_right: np.ndarray,
    width_tolerance: float,
    gap_share: float,
    min_half_width: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Walls (closed polylines, (M, 2) each) and the half-widths they were built with.

    Where the ray along a vertex's normal meets another part of the centerline at distance h
    (the two legs of a hairpin, parallel stretches) and the half-width exceeds gap_share * h,
    that side is narrowed to gap_share * h: the two roads keep a divider of (1 - 2 gap_share) h
    between them instead of merging; narrower than min_half_width is a TrackError. Returns
    (left wall, right wall, w_left, w_right).

    width_tolerance: the fraction of its half-width by which a wall vertex may come closer to
    the centerline than intended (a discretisation allowance at trimmed corners); a vertex
    closer than that means the road overlaps itself and raises TrackError.
    """
    c = np.asarray(centerline, dtype=np.float64)
    normal = geometry.vertex_normals(c)
    # The narrowing holds over one half-width of arc either side, so that the vertices around
    # a hairpin's apex (whose normals run between the legs and meet nothing) narrow with it.
    seg = np.hypot(*(np.roll(c, -1, axis=0) - c).T)
    reach = int(np.ceil(max(np.max(w_left), np.max(w_right)) / np.min(seg)))
    reach = min(reach, (len(c) - 1) // 2)
    walls, widths = [], []
    for width, sign in ((np.asarray(w_left), 1.0), (np.asarray(w_right), -1.0)):
        limit = gap_share * clearance(c, sign * normal, np.max(width) / gap_share)
        window = np.concatenate([limit[len(c) - reach :], limit, limit[:reach]])
        limit = np.lib.stride_tricks.sliding_window_view(window, 2 * reach + 1).min(axis=1)
        width = np.minimum(width, limit)
        if np.min(width) < min_half_width:
            k = int(np.argmin(width))
            raise TrackError(
                f"the road narrows to {width[k]:.2f} m on the {'left' if sign > 0 else 'right'} "
                f"near ({c[k, 0]:.2f}, {c[k, 1]:.2f}), below min_half_width={min_half_width} m: "
                f"another part of the track is only {limit[k] / gap_share:.2f} m away",
                index=k,
            )
        offset = c + sign * width[:, None] * normal
        walls.append(remove_loops(np.hstack([offset, width[:, None]])))
        widths.append(width)
    _check_annulus(c, walls[0], walls[1], width_tolerance)
    return walls[0][:, :2].copy(), walls[1][:, :2].copy(), widths[0], widths[1]
