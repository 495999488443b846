"""Which wall pieces a car's footprint could touch: a 2-D test that spares MuJoCo's contact
check wherever every wall is clearly apart from the footprint (nearly every physics step).

Every solid piece behind a wall segment (wall_pieces.py: a box of the wall thickness, or the
part of it that the corner clipping keeps) lies inside that segment's box, so a footprint
farther than `margin` from every such box, in the plane, touches no wall: walls span the
footprint's height band (scene.WallScene), and MuJoCo reports contacts only at a distance below
its geom margin (0 here) plus its collision tolerances (about a micrometre for the convex
prisms), far below `margin`. Elsewhere MuJoCo decides, so the answer is MuJoCo's everywhere.

The boxes are indexed by a grid of square cells, each listing the boxes within reach of any
point in it (reach: the footprint's circumradius plus the margin); a query tests the few boxes
of the cell holding the footprint's centre by separating axes, compiled (numba, cached beside
this file).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numba
import numpy as np

from f1exp.sim.wall_pieces import away_from_road, validate_walls


class WallProximity:
    """`near(x, y, yaw)`: whether a wall box may lie within `margin` of the footprint at that
    base_link pose (False: it certainly does not). `footprint` is a scene.Footprint."""

    def __init__(
        self, walls: Sequence[np.ndarray], thickness: float, footprint, margin: float
    ) -> None:
        if margin <= 0:
            raise ValueError(f"sim.contact_margin must be > 0 m, got {margin}")
        polys = validate_walls(walls)
        a = np.vstack(polys)
        b = np.vstack([np.roll(p, -1, axis=0) for p in polys])
        n = np.vstack(away_from_road(polys))
        length = np.hypot(*(b - a).T)
        # Per box: centre x, y; unit direction along the segment x, y; half length; half thickness.
        centre = 0.5 * (a + b) + 0.5 * thickness * n
        u = (b - a) / length[:, None]
        self.boxes = np.column_stack([centre, u, 0.5 * length, np.full(len(a), 0.5 * thickness)])
        half = (0.5 * footprint.length, 0.5 * footprint.width)
        self.footprint = np.array([footprint.center_offset, *half, float(margin)])
        self.cell = math.hypot(*half) + margin  # the reach
        corners = np.stack([a, b, b + thickness * n, a + thickness * n])
        low, high = corners.min(axis=0) - self.cell, corners.max(axis=0) + self.cell
        self.origin = low.min(axis=0)
        first = np.floor((low - self.origin) / self.cell).astype(np.int64)
        last = np.floor((high - self.origin) / self.cell).astype(np.int64)
        self.rows = int(last[:, 1].max()) + 1
        self.cols = int(last[:, 0].max()) + 1
        keys, items = [], []
        for k in range(len(a)):
            ix, iy = np.meshgrid(
                np.arange(first[k, 0], last[k, 0] + 1), np.arange(first[k, 1], last[k, 1] + 1)
            )
            keys.append((ix * self.rows + iy).ravel())
            items.append(np.full(ix.size, k))
        keys, items = np.concatenate(keys), np.concatenate(items)
        order = np.argsort(keys, kind="stable")
        self.keys, start = np.unique(keys[order], return_index=True)
        self.start = np.append(start, len(order)).astype(np.int64)
        self.items = items[order].astype(np.int64)
        grid = np.array([*self.origin, self.cell, self.cols, self.rows])
        # what near_wall reads after the pose, in its order
        self.arrays = (self.footprint, grid, self.keys, self.start, self.items, self.boxes)

    def near(self, x: float, y: float, yaw: float) -> bool:
        return near_wall(x, y, math.cos(yaw), math.sin(yaw), *self.arrays)


@numba.njit(cache=True)
def near_wall(x, y, c, s, footprint, grid, keys, start, items, boxes):
    """See WallProximity.near; c, s: cos and sin of the yaw."""
    offset, h1, h2, margin = footprint[0], footprint[1], footprint[2], footprint[3]
    fx, fy = x + offset * c, y + offset * s  # the footprint's centre
    gx, gy = (fx - grid[0]) / grid[2], (fy - grid[1]) / grid[2]
    if not (0.0 <= gx < grid[3] and 0.0 <= gy < grid[4]):
        return not (math.isfinite(gx) and math.isfinite(gy))  # off the grid: no wall in reach
    key = int(gx) * int(grid[4]) + int(gy)
    i = np.searchsorted(keys, key)
    if i == keys.shape[0] or keys[i] != key:
        return False
    for j in range(start[i], start[i + 1]):
        k = items[j]
        dx, dy, ux, uy = boxes[k, 0] - fx, boxes[k, 1] - fy, boxes[k, 2], boxes[k, 3]
        b1, b2 = boxes[k, 4], boxes[k, 5]
        cu, su = abs(ux * c + uy * s), abs(uy * c - ux * s)  # |cos|, |sin| between the boxes
        # Gap between the two boxes' shadows on each of the four axes (both boxes' sides).
        if abs(dx * c + dy * s) - h1 - b1 * cu - b2 * su > margin:
            continue
        if abs(dy * c - dx * s) - h2 - b1 * su - b2 * cu > margin:
            continue
        if abs(dx * ux + dy * uy) - b1 - h1 * cu - h2 * su > margin:
            continue
        if abs(dy * ux - dx * uy) - b2 - h1 * su - h2 * cu > margin:
            continue
        return True
    return False
