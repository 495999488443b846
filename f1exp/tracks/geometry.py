"""Polyline geometry shared by the track code and everyone else (walls, contacts, rendering).

Polylines are (N, 2) float arrays of vertices. A closed polyline has N segments: vertex i to
vertex (i + 1) % N, and its last vertex does not repeat the first. Everything is vectorised in
numpy; the self-intersection search hashes segments into a uniform grid so it costs O(N) on
evenly sampled tracks instead of O(N^2).
"""

from __future__ import annotations

import numpy as np

# Points and segments processed per block in the brute-force nearest-segment search: bounds the
# (points x segments) temporaries to a few MB whatever the query size.
_BLOCK_ELEMENTS = 1 << 18
# Consecutive points that share one candidate set of segments in the pruned searches.
NEAR_BLOCK = 64


def segments(poly: np.ndarray, closed: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Start and end points of each segment of a polyline, each (S, 2)."""
    p = np.asarray(poly, dtype=np.float64)
    end = np.roll(p, -1, axis=0) if closed else p[1:]
    return (p if closed else p[:-1]), end


def cumulative_length(poly: np.ndarray, closed: bool = True) -> np.ndarray:
    """Arc length at each vertex, and the total length as the last entry: shape (S + 1,)."""
    a, b = segments(poly, closed)
    return np.concatenate([[0.0], np.cumsum(np.hypot(*(b - a).T))])


def signed_area(poly: np.ndarray) -> float:
    """Shoelace area of a closed polyline: > 0 when it runs counter-clockwise."""
    a, b = segments(poly, closed=True)
    return 0.5 * float(np.sum(a[:, 0] * b[:, 1] - b[:, 0] * a[:, 1]))


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


def segments_intersect(
    p1: np.ndarray, p2: np.ndarray, q1: np.ndarray, q2: np.ndarray
) -> np.ndarray:
    """Whether segment p1-p2 meets segment q1-q2 (touching and collinear overlap count).

    Orientation test: the segments meet when each one's endpoints lie on opposite sides of (or
    on) the other's supporting line, with the collinear case decided by a bounding-box overlap.
    """
    d1 = _cross(q2 - q1, p1 - q1)
    d2 = _cross(q2 - q1, p2 - q1)
    d3 = _cross(p2 - p1, q1 - p1)
    d4 = _cross(p2 - p1, q2 - p1)
    straddle = (d1 * d2 <= 0) & (d3 * d4 <= 0)
    lo_p, hi_p = np.minimum(p1, p2), np.maximum(p1, p2)
    lo_q, hi_q = np.minimum(q1, q2), np.maximum(q1, q2)
    boxes_meet = np.all((lo_p <= hi_q) & (lo_q <= hi_p), axis=-1)
    # Without the box test, two collinear but disjoint segments would pass the straddle test.
    return straddle & boxes_meet


def intersection_parameter(
    p1: np.ndarray, p2: np.ndarray, q1: np.ndarray, q2: np.ndarray
) -> np.ndarray:
    """t with p1 + t (p2 - p1) on the line through q1, q2 (1.0 where the lines are parallel)."""
    denom = _cross(p2 - p1, q2 - q1)
    safe = np.where(denom == 0, 1.0, denom)
    return np.where(denom == 0, 1.0, _cross(q1 - p1, q2 - q1) / safe)


def _grid_candidates(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Pairs (i < j) of segments whose bounding boxes share a grid cell, shape (K, 2).

    The cell is as large as the longest segment, so a segment's box covers at most 2 x 2 cells
    and two segments that meet always share one.
    """
    n = len(a)
    cell = max(float(np.max(np.abs(b - a))), np.finfo(float).tiny)
    lo = np.floor(np.minimum(a, b) / cell).astype(np.int64)
    hi = np.floor(np.maximum(a, b) / cell).astype(np.int64)
    origin = lo.min(axis=0)
    rows = int(hi[:, 1].max() - origin[1]) + 1
    keys, ids = [], []
    for cx in (lo[:, 0], hi[:, 0]):
        for cy in (lo[:, 1], hi[:, 1]):
            keys.append((cx - origin[0]) * rows + (cy - origin[1]))
            ids.append(np.arange(n))
    entry = np.unique(np.concatenate(keys) * n + np.concatenate(ids))
    cell_key, seg = entry // n, entry % n
    # cell_key is sorted: every entry pairs with the later entries of its cell.
    e = len(cell_key)
    starts = np.flatnonzero(np.r_[True, cell_key[1:] != cell_key[:-1]])
    group_end = np.repeat(np.r_[starts[1:], e], np.diff(np.r_[starts, e]))
    counts = group_end - np.arange(e) - 1
    first = np.repeat(np.arange(e), counts)
    second = first + 1 + np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    i, j = seg[first], seg[second]
    pair = np.unique(np.minimum(i, j) * n + np.maximum(i, j))
    pairs = np.stack([pair // n, pair % n], axis=1)
    return pairs[pairs[:, 0] != pairs[:, 1]]


def close_pairs(points: np.ndarray, distance: float) -> np.ndarray:
    """Pairs (i < j) of points nearer than `distance` to each other, shape (K, 2).

    Points are hashed into square cells of side `distance`; only points in the same or a
    neighbouring cell are compared, O(N) for evenly sampled tracks instead of O(N^2)."""
    p = np.asarray(points, dtype=np.float64)
    cell = np.floor((p - p.min(axis=0)) / distance).astype(np.int64)
    rows = int(cell[:, 1].max()) + 3  # a margin row: the neighbours of the top row stay apart
    key = (cell[:, 0] + 1) * rows + (cell[:, 1] + 1)
    order = np.argsort(key, kind="stable")
    sorted_key = key[order]
    found = []
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            target = key + dx * rows + dy
            lo = np.searchsorted(sorted_key, target, side="left")
            hi = np.searchsorted(sorted_key, target, side="right")
            count = hi - lo
            i = np.repeat(np.arange(len(p)), count)
            j = order[np.repeat(lo, count) + np.arange(count.sum()) - np.repeat(
                np.cumsum(count) - count, count)]  # fmt: skip
            keep = i < j
            found.append(np.stack([i[keep], j[keep]], axis=1))
    pairs = np.concatenate(found)
    gap = p[pairs[:, 0]] - p[pairs[:, 1]]
    return pairs[np.hypot(gap[:, 0], gap[:, 1]) < distance]


def crossing_pairs(a: np.ndarray, b: np.ndarray, skip_adjacent: int | None = None) -> np.ndarray:
    """Pairs (i < j) of segments a[k]-b[k] that meet, shape (K, 2).

    `skip_adjacent=S` ignores pairs that share a vertex in a closed polyline of S segments
    (|i - j| == 1 or S - 1); `None` tests every pair.
    """
    if len(a) < 2:
        return np.zeros((0, 2), dtype=np.int64)
    pairs = _grid_candidates(a, b)
    if skip_adjacent is not None:
        gap = pairs[:, 1] - pairs[:, 0]
        pairs = pairs[(gap != 1) & (gap != skip_adjacent - 1)]
    i, j = pairs[:, 0], pairs[:, 1]
    return pairs[segments_intersect(a[i], b[i], a[j], b[j])]


def self_intersections(poly: np.ndarray, closed: bool = True) -> np.ndarray:
    """Pairs (i < j) of non-adjacent segments of a polyline that meet, shape (K, 2)."""
    a, b = segments(poly, closed)
    if closed:
        return crossing_pairs(a, b, skip_adjacent=len(a))
    pairs = crossing_pairs(a, b)
    return pairs[pairs[:, 1] - pairs[:, 0] > 1]


def is_simple(poly: np.ndarray, closed: bool = True) -> bool:
    """True when no two non-adjacent segments of the polyline meet."""
    return len(self_intersections(poly, closed)) == 0


def polylines_cross(p: np.ndarray, q: np.ndarray, closed: bool = True) -> np.ndarray:
    """Pairs (segment of p, segment of q) that meet, shape (K, 2)."""
    pa, pb = segments(p, closed)
    qa, qb = segments(q, closed)
    pairs = crossing_pairs(np.concatenate([pa, qa]), np.concatenate([pb, qb]))
    n = len(pa)
    pairs = pairs[(pairs[:, 0] < n) & (pairs[:, 1] >= n)]
    return np.stack([pairs[:, 0], pairs[:, 1] - n], axis=1)


def segments_near(
    points: np.ndarray, lo: np.ndarray, hi: np.ndarray, distance: float
) -> np.ndarray:
    """Indices of the segments whose bounding boxes [lo, hi] come within `distance` of the
    bounding box of `points`: a superset of the segments within that distance of any point."""
    box_lo, box_hi = points.min(axis=0) - distance, points.max(axis=0) + distance
    return np.flatnonzero(np.all((lo <= box_hi) & (hi >= box_lo), axis=1))


def _nearest_block(q, a, d, len2):
    """Brute force over segments a + t d for the points q: (index, t, squared distance)."""
    rx = q[:, 0:1] - a[:, 0]
    ry = q[:, 1:2] - a[:, 1]
    t = np.clip((rx * d[:, 0] + ry * d[:, 1]) / len2, 0.0, 1.0)
    rx -= t * d[:, 0]
    ry -= t * d[:, 1]
    gap2 = rx * rx + ry * ry
    k = np.argmin(gap2, axis=1)
    rows = np.arange(len(k))
    return k, t[rows, k], gap2[rows, k]


def nearest_on_segments(
    points: np.ndarray, a: np.ndarray, b: np.ndarray, within: float | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For each point, the nearest of the segments a[k]-b[k].

    Returns (segment index, parameter t in [0, 1] along it, signed distance), each shaped like
    points[..., 0]; the distance is > 0 where the point lies left of the segment's direction.
    Brute force over all segments, unless `within` (m) is given: then points go in blocks of
    consecutive ones (keep neighbours adjacent, as along a polyline), each block searching only
    the segments near its bounding box, and any point with no segment within that distance is
    searched again over all. The answer is the same either way.
    """
    q = np.asarray(points, dtype=np.float64)
    shape = q.shape[:-1]
    q = q.reshape(-1, 2)
    d = b - a
    len2 = np.maximum(np.einsum("ij,ij->i", d, d), np.finfo(float).tiny)
    index = np.empty(len(q), dtype=np.int64)
    t = np.empty(len(q))
    if within is None:
        rows = max(1, _BLOCK_ELEMENTS // max(1, len(a)))
        for lo in range(0, len(q), rows):
            k, tt, _ = _nearest_block(q[lo : lo + rows], a, d, len2)
            index[lo : lo + rows], t[lo : lo + rows] = k, tt
    else:
        seg_lo, seg_hi = np.minimum(a, b), np.maximum(a, b)
        far = np.ones(len(q), dtype=bool)
        for lo in range(0, len(q), NEAR_BLOCK):
            block = slice(lo, lo + NEAR_BLOCK)
            cand = segments_near(q[block], seg_lo, seg_hi, within)
            if len(cand):
                k, tt, gap2 = _nearest_block(q[block], a[cand], d[cand], len2[cand])
                index[block], t[block], far[block] = cand[k], tt, gap2 > within**2
        if np.any(far):
            index[far], t[far], _ = nearest_on_segments(q[far], a, b)
    foot = a[index] + t[:, None] * d[index]
    side = np.sign(_cross(d[index], q - foot))
    dist = side * np.hypot(*(q - foot).T)
    return index.reshape(shape), t.reshape(shape), dist.reshape(shape)


def point_in_polygon(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Even-odd rule: whether each point lies inside the closed polyline (ray cast along +x)."""
    q = np.asarray(points, dtype=np.float64)
    shape = q.shape[:-1]
    q = q.reshape(-1, 2)
    a, b = segments(poly, closed=True)
    inside = np.zeros(len(q), dtype=bool)
    rows = max(1, _BLOCK_ELEMENTS // max(1, len(a)))
    for lo in range(0, len(q), rows):
        x, y = q[lo : lo + rows, 0:1], q[lo : lo + rows, 1:2]
        spans = (a[:, 1] > y) != (b[:, 1] > y)
        dy = np.where(b[:, 1] == a[:, 1], 1.0, b[:, 1] - a[:, 1])
        x_cross = a[:, 0] + (y - a[:, 1]) * (b[:, 0] - a[:, 0]) / dy
        inside[lo : lo + rows] = np.count_nonzero(spans & (x < x_cross), axis=1) % 2 == 1
    return inside.reshape(shape)


def resample_closed(poly: np.ndarray, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """Evenly spaced vertices along a closed polyline, about `spacing` metres apart.

    Returns (points (M, 2), where (M,)): where[m] is the fractional vertex index of the input at
    which output vertex m lies (in [0, N)), to carry per-vertex data (widths, file lines) along
    with `interp_closed`. M = round(length / spacing), and the first output vertex is input 0.
    """
    p = np.asarray(poly, dtype=np.float64)
    cum = cumulative_length(p)
    count = max(3, int(round(cum[-1] / spacing)))
    targets = np.arange(count) * (cum[-1] / count)
    loop = np.vstack([p, p[:1]])
    out = np.stack([np.interp(targets, cum, loop[:, 0]), np.interp(targets, cum, loop[:, 1])], 1)
    return out, np.interp(targets, cum, np.arange(len(p) + 1.0))


def interp_closed(values: np.ndarray, where: np.ndarray) -> np.ndarray:
    """Values given at the vertices of a closed polyline, linearly read at fractional indices."""
    v = np.asarray(values, dtype=np.float64)
    n = len(v)
    return np.interp(np.mod(where, n), np.arange(n + 1.0), np.append(v, v[0]))


def smooth_closed(poly: np.ndarray, sigma: float) -> np.ndarray:
    """Periodic Gaussian smoothing of a closed polyline, sigma in vertices (0 = unchanged).

    Applied in the frequency domain: the Fourier transform of a Gaussian of standard deviation
    sigma samples is exp(-2 pi^2 sigma^2 f^2), f in cycles per sample, so the wrap-around is exact.
    """
    p = np.asarray(poly, dtype=np.float64)
    if sigma <= 0:
        return p.copy()
    f = np.fft.rfftfreq(len(p))
    gain = np.exp(-2.0 * np.pi**2 * sigma**2 * f**2)
    return np.fft.irfft(np.fft.rfft(p, axis=0) * gain[:, None], n=len(p), axis=0)


def vertex_normals(poly: np.ndarray) -> np.ndarray:
    """Unit left normals at the vertices of a closed polyline (central-difference tangents)."""
    p = np.asarray(poly, dtype=np.float64)
    tangent = np.roll(p, -1, axis=0) - np.roll(p, 1, axis=0)
    tangent /= np.maximum(np.hypot(*tangent.T), np.finfo(float).tiny)[:, None]
    return np.stack([-tangent[:, 1], tangent[:, 0]], axis=1)


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """Angles mapped into [-pi, pi)."""
    return np.mod(np.asarray(angle) + np.pi, 2.0 * np.pi) - np.pi
