"""Nearest-segment search on a closed centerline: the hot path of `Track.project`.

Two code paths give the same answer. Batches run vectorised over (points x segments): all
segments, or a window of segments around a hint index. A single point (the env's every step)
avoids numpy's per-call overhead: the window search is compiled (window_search.py, over a
contiguous slice of wrap-padded arrays), and the rare global search prunes segments by a lower
bound first (a point is at least |q - midpoint| - length/2 from a segment), then tests the few
survivors exactly.
"""

from __future__ import annotations

import math

import numpy as np

from f1exp.tracks import geometry


class SegmentSearch:
    """Nearest point on the segments of a closed polyline; `window` segments each side of a hint."""

    def __init__(self, poly: np.ndarray, window: int) -> None:
        a, b = geometry.segments(poly)
        self.a, self.d = a, b - a
        self.inv_len2 = 1.0 / np.einsum("ij,ij->i", self.d, self.d)
        self.n = len(a)
        self.window = min(int(window), (self.n - 1) // 2)
        self.offsets = np.arange(-self.window, self.window + 1)
        self.mid = a + 0.5 * self.d
        self.half_len = 0.5 * np.sqrt(1.0 / self.inv_len2)
        # Columns ax, ay, dx, dy, 1/len^2, padded by `window` entries at both ends, so that the
        # window around any index is one contiguous slice.
        cols = np.column_stack([a, self.d, self.inv_len2])
        w = self.window
        self.padded = np.ascontiguousarray(np.vstack([cols[self.n - w :], cols, cols[:w]]).T)

    def _finish(self, q: np.ndarray, k: np.ndarray, t: np.ndarray) -> np.ndarray:
        """Signed distance (> 0 = left of segment k's direction) from q to its foot on k."""
        d = self.d[k]
        gap = q - (self.a[k] + t[:, None] * d)
        side = np.sign(d[:, 0] * gap[:, 1] - d[:, 1] * gap[:, 0])
        return side * np.hypot(gap[:, 0], gap[:, 1])

    def batch(self, q: np.ndarray, hint: np.ndarray | None):
        """(segment, t, signed distance) for points q (P, 2); hint: (P,) segment indices or None."""
        if hint is None:
            k, t, lateral = geometry.nearest_on_segments(q, self.a, self.a + self.d)
            return k, t, lateral
        idx = (hint[:, None] + self.offsets) % self.n
        d = self.d[idx]
        rel = q[:, None, :] - self.a[idx]
        t = np.clip(np.einsum("pij,pij->pi", rel, d) * self.inv_len2[idx], 0.0, 1.0)
        gap = rel - t[..., None] * d
        j = np.argmin(np.einsum("pij,pij->pi", gap, gap), axis=1)
        rows = np.arange(len(q))
        k, t = idx[rows, j], t[rows, j]
        # A minimum on the window's edge may continue beyond it: search those points globally.
        edge = (j == 0) | (j == 2 * self.window)
        if np.any(edge):
            k[edge], t[edge], _ = geometry.nearest_on_segments(q[edge], self.a, self.a + self.d)
        return k, t, self._finish(q, k, t)

    def _exact(self, x: float, y: float, cand: np.ndarray) -> tuple[int, float]:
        a, d = self.a[cand], self.d[cand]
        rx, ry = x - a[:, 0], y - a[:, 1]
        t = np.minimum(np.maximum((rx * d[:, 0] + ry * d[:, 1]) * self.inv_len2[cand], 0.0), 1.0)
        gx, gy = rx - t * d[:, 0], ry - t * d[:, 1]
        j = int(np.argmin(gx * gx + gy * gy))
        return int(cand[j]), float(t[j])

    def point(self, x: float, y: float, hint: int | None) -> tuple[int, float, float]:
        """(segment, t, signed distance) for one point; hint: a segment index or None."""
        if hint is not None:
            j, t, gx, gy, cross = _nearest_in_window(self.padded, x, y, hint, self.window)
            if 0 < j < 2 * self.window:
                return (hint + j - self.window) % self.n, t, _signed_length(gx, gy, cross)
        reach = np.hypot(self.mid[:, 0] - x, self.mid[:, 1] - y)
        cand = np.flatnonzero(reach - self.half_len <= reach.min())
        k, t = self._exact(x, y, cand)
        return k, t, self._signed(x, y, k, t)

    def _signed(self, x: float, y: float, k: int, t: float) -> float:
        (ax, ay), (dx, dy) = self.a[k], self.d[k]
        gx, gy = x - ax - t * dx, y - ay - t * dy
        return _signed_length(gx, gy, dx * gy - dy * gx)


def _signed_length(gx: float, gy: float, cross: float) -> float:
    """|gap| signed by the side (cross > 0: left). Python's hypot, not the compiled one: the
    two may differ in the last bit, and the lateral offset feeds rewards."""
    return math.copysign(math.hypot(gx, gy), cross) if cross != 0.0 else 0.0


def _nearest_in_window(*args):
    """window_search.nearest_in_window, imported at the first call: numba's import takes about
    a second, and `import f1exp` must stay quick. The stub then puts the kernel in its place."""
    global _nearest_in_window
    from f1exp.tracks.window_search import nearest_in_window as _nearest_in_window

    return _nearest_in_window(*args)
