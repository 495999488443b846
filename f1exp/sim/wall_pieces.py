"""The solid pieces behind a wall polyline: one per segment, for contacts (and box rays).

Each segment gets the box of the wall's thickness lying behind it, on the side away from the road,
so that its road-side face is the segment itself. Where the wall turns sharply the boxes would
reach past the corner: at a corner whose angle on the far side is below 90 degrees (the tip of a
spike the walls make at a trimmed hairpin) the end of one box pokes out in front of the
neighbouring segment, into the road. So each box is clipped at the bisector of the corner at each
end; the two pieces of a corner then meet on the bisector and nothing crosses the polyline. A piece
the clip leaves unchanged stays a box (cheap box-box contacts); a clipped one becomes a convex
polygon, extruded to a convex mesh, which MuJoCo collides against exactly (its own hull).

Which side is the road follows from nesting: a wall inside an even number of other walls bounds the
road from outside (the road is inside it), an odd number marks an island.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from f1exp.tracks.geometry import point_in_polygon, signed_area


def validate_walls(walls: Sequence[np.ndarray]) -> list[np.ndarray]:
    """Closed (M, 2) finite polylines, at least one; a clear error naming the bad one."""
    out = []
    for i, w in enumerate(walls):
        p = np.asarray(w, dtype=np.float64)
        if p.ndim != 2 or p.shape[1] != 2 or len(p) < 3:
            raise ValueError(f"walls[{i}] must be an (M >= 3, 2) polyline, got shape {p.shape}")
        if not np.all(np.isfinite(p)):
            raise ValueError(f"walls[{i}] has non-finite vertices")
        if np.any(np.hypot(*(np.roll(p, -1, 0) - p).T) == 0):
            raise ValueError(f"walls[{i}] repeats a vertex (zero-length segment)")
        out.append(p)
    if not out:
        raise ValueError("a scene needs at least one wall polyline")
    return out


def away_from_road(walls: list[np.ndarray]) -> list[np.ndarray]:
    """Per wall, the unit normal of each segment pointing away from the road, (M, 2) each."""
    normals = []
    for i, p in enumerate(walls):
        depth = sum(bool(point_in_polygon(p[0], q)) for j, q in enumerate(walls) if j != i)
        road_inside = depth % 2 == 0
        d = np.roll(p, -1, axis=0) - p
        right = np.stack([d[:, 1], -d[:, 0]], axis=1) / np.hypot(*d.T)[:, None]
        # For a counter-clockwise loop the right normal points out of the enclosed region.
        ccw = signed_area(p) > 0
        normals.append(right if ccw == road_inside else -right)
    return normals


@dataclass(frozen=True)
class WallPieces:
    """The pieces of one wall. Boxes: centre (B, 2), half length (B,), yaw (B,) of the segments
    in `box_index`; polygons: convex (K_j, 2) outlines of the clipped segments in `poly_index`."""

    box_center: np.ndarray
    box_half_length: np.ndarray
    box_yaw: np.ndarray
    box_index: np.ndarray
    polygons: list[np.ndarray]
    poly_index: np.ndarray


def _clip(poly: np.ndarray, origin: np.ndarray, keep: np.ndarray) -> np.ndarray:
    """Sutherland-Hodgman: the part of a convex polygon where (x - origin) . keep >= 0."""
    side = (poly - origin) @ keep
    out = []
    for k in range(len(poly)):
        a, b, sa, sb = poly[k], poly[(k + 1) % len(poly)], side[k], side[(k + 1) % len(poly)]
        if sa >= 0:
            out.append(a)
        if (sa >= 0) != (sb >= 0):
            out.append(a + (b - a) * (sa / (sa - sb)))
    return np.array(out)


def wall_pieces(p: np.ndarray, n: np.ndarray, thickness: float, tag: str) -> WallPieces:
    """Clip each segment's box at the corner bisectors (see the module docstring)."""
    a, b = p, np.roll(p, -1, axis=0)
    seg = b - a
    length = np.hypot(*seg.T)
    d = seg / length[:, None]
    bisector = n + np.roll(n, 1, axis=0)  # at vertex i, between segments i - 1 and i
    norm = np.hypot(*bisector.T)
    if np.any(norm < 1e-9):
        i = int(np.argmin(norm))
        raise ValueError(f"{tag} turns back on itself at vertex {i} ({p[i].tolist()})")
    bisector /= norm[:, None]
    # Keep-side normals of the bisector lines: towards the segment's own side of its start corner
    # and of its end corner.
    start_keep = d - np.sum(d * bisector, axis=1, keepdims=True) * bisector
    end_bis = np.roll(bisector, -1, axis=0)
    end_keep = -d - np.sum(-d * end_bis, axis=1, keepdims=True) * end_bis
    corners = np.stack([a, b, b + thickness * n, a + thickness * n], axis=1)  # (M, 4, 2)
    # A tolerance of a nanometre keeps round-off at the shared vertex from counting as a poke.
    tol = 1e-9
    pokes = np.any(np.einsum("mkj,mj->mk", corners - a[:, None], start_keep) < -tol, axis=1)
    pokes |= np.any(np.einsum("mkj,mj->mk", corners - b[:, None], end_keep) < -tol, axis=1)
    boxes = np.flatnonzero(~pokes)
    clipped = np.flatnonzero(pokes)
    polygons = []
    for i in clipped:
        poly = _clip(corners[i], a[i], start_keep[i])
        polygons.append(_clip(poly, b[i], end_keep[i]))
    return WallPieces(
        box_center=0.5 * (a[boxes] + b[boxes]) + 0.5 * thickness * n[boxes],
        box_half_length=0.5 * length[boxes],
        box_yaw=np.arctan2(d[boxes, 1], d[boxes, 0]),
        box_index=boxes,
        polygons=polygons,
        poly_index=clipped,
    )
