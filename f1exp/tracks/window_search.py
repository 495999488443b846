"""The window search of SegmentSearch.point (projection.py), compiled (numba, cached beside this
file): the env projects the car once per step, where numpy's per-call overhead on a window of
a few dozen segments cost 20 times the arithmetic. The same operations in the same order as the
numpy form it replaced, so the results are bit-equal (tests/tracks/test_projection_kernel.py).
"""

from __future__ import annotations

import math

import numba


@numba.njit(cache=True)
def nearest_in_window(padded, x, y, hint, window):
    """The nearest of the 2 window + 1 segments from column `hint` of `padded` (rows ax, ay, dx,
    dy, 1/len^2): (j, t, gap x, gap y, d x gap), the first j of the smallest squared gap, as
    np.argmin picks it (-1 where none is finite)."""
    best_j, best_d2, best_t, best_gx, best_gy = -1, math.inf, 0.0, 0.0, 0.0
    for j in range(2 * window + 1):
        c = hint + j
        ax, ay, dx, dy = padded[0, c], padded[1, c], padded[2, c], padded[3, c]
        rx, ry = x - ax, y - ay
        t = min(max((rx * dx + ry * dy) * padded[4, c], 0.0), 1.0)
        gx, gy = rx - t * dx, ry - t * dy
        d2 = gx * gx + gy * gy
        if d2 < best_d2:
            best_j, best_d2, best_t, best_gx, best_gy = j, d2, t, gx, gy
    if best_j < 0:  # no finite distance (a non-finite point): the caller searches globally
        return best_j, best_t, best_gx, best_gy, 0.0
    c = hint + best_j
    cross = padded[2, c] * best_gy - padded[3, c] * best_gx
    return best_j, best_t, best_gx, best_gy, cross
