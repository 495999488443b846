"""The compiled window search of SegmentSearch.point (f1exp.tracks.window_search) against its
numpy form (the code it replaced): the same segment, parameter and signed distance, bit for
bit, on random points and hints; and the fallback to the global search where the window's
minimum is on its edge."""

from __future__ import annotations

import math

import numpy as np
import pytest

from f1exp.tracks import Track
from f1exp.tracks.projection import SegmentSearch
from f1exp.tracks.window_search import nearest_in_window

WIDTH_TOLERANCE, GAP_SHARE, MIN_HALF, WINDOW = 0.05, 0.4, 0.3, 3.0  # conf/track defaults


def numpy_window(search: SegmentSearch, x: float, y: float, hint: int):
    """The numpy window search: (segment, t, signed distance), or None on the window's edge."""
    ax, ay, dx, dy, inv = search.padded[:, hint : hint + 2 * search.window + 1]
    rx, ry = x - ax, y - ay
    t = np.minimum(np.maximum((rx * dx + ry * dy) * inv, 0.0), 1.0)
    gx, gy = rx - t * dx, ry - t * dy
    j = int(np.argmin(gx * gx + gy * gy))
    if not 0 < j < 2 * search.window:
        return None
    k, tj = (hint + j - search.window) % search.n, float(t[j])
    (ax, ay), (dx, dy) = search.a[k], search.d[k]
    gx, gy = x - ax - tj * dx, y - ay - tj * dy
    cross = dx * gy - dy * gx
    return k, tj, math.copysign(math.hypot(gx, gy), cross) if cross != 0.0 else 0.0


def wobbly_loop(n=900, seed=0):
    """A closed loop of uneven radius and vertex spacing: segments of many lengths."""
    rng = np.random.default_rng(seed)
    u = np.sort(rng.uniform(0, 2 * np.pi, n))
    r = 20.0 + 3.0 * np.sin(3 * u) + 1.5 * np.cos(7 * u)
    pts = np.stack([r * np.cos(u), 0.6 * r * np.sin(u)], 1)
    return Track("wobbly", pts, 1.0, 1.0, WIDTH_TOLERANCE, GAP_SHARE, MIN_HALF, WINDOW)


def check_points(track: Track, count: int, rng) -> int:
    search = track._search
    s_true = rng.uniform(0.0, track.length, count)
    poses = track.pose_at(s_true, rng.uniform(-1.0, 1.0, count))
    hints = np.searchsorted(track.s, (s_true + rng.uniform(-1.0, 1.0, count)) % track.length) - 1
    inside = 0
    for (x, y, _), hint in zip(poses, np.clip(hints, 0, search.n - 1).tolist(), strict=True):
        want = numpy_window(search, x, y, hint)
        got = search.point(x, y, hint)
        if want is not None:
            inside += 1
            assert got == want and math.copysign(1, got[2]) == math.copysign(1, want[2])
            assert type(got[0]) is int and type(got[1]) is float and type(got[2]) is float
        else:  # the global search: the same answer as without a hint
            assert got == search.point(x, y, None)
    return inside


def test_compiled_window_equals_numpy_on_a_wobbly_loop():
    assert check_points(wobbly_loop(), 3000, np.random.default_rng(1)) > 2900


def test_compiled_window_equals_numpy_on_spielberg(real_tracks):
    from hydra.utils import instantiate

    from f1exp.config import group_option

    cfg = group_option("track", "csv")
    cfg.path = str(real_tracks / "Spielberg_centerline.csv")
    assert check_points(instantiate(cfg), 3000, np.random.default_rng(2)) > 2900


@pytest.mark.parametrize("point", [(np.nan, 0.0), (0.0, np.inf)])
def test_a_point_without_finite_window_distances_goes_global(point):
    search = wobbly_loop()._search
    x, y = point
    assert numpy_window(search, x, y, 10) is None
    j = nearest_in_window(search.padded, x, y, 10, search.window)[0]
    assert not 0 < j < 2 * search.window  # so SegmentSearch.point searches globally


def test_project_point_equals_project():
    track = wobbly_loop()
    rng = np.random.default_rng(3)
    for x, y, _ in track.pose_at(rng.uniform(0, track.length, 50), rng.uniform(-1, 1, 50)):
        hint = float(rng.uniform(0, track.length))
        assert track.project_point(x, y, hint) == track.project(np.array([x, y]), hint=hint)
        assert track.project_point(x, y) == track.project(np.array([x, y]))
