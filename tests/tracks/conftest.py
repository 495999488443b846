"""Fixtures for the track tests: geometry checks written independently of f1exp.tracks.geometry.

The `check` fixture hands the functions below to the tests (the test suite imports modules in
importlib mode, where test helpers cannot be imported by name).

Segment intersection here solves the 2 x 2 system p1 + t (p2 - p1) = q1 + u (q2 - q1) for
(t, u), on the pairs a sweep over x finds (rather than the package's orientation test on pairs
from a grid); distances are brute force over all segments.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
from hydra.utils import get_method
from omegaconf import OmegaConf

from f1exp.config import group_option

CONF_TRACK = Path(__file__).resolve().parents[2] / "conf" / "track"
SHARED = Path(__file__).resolve().parents[3] / "shared" / "tracks" / "f1tenth_racetracks"


@pytest.fixture(scope="session")
def check():
    """This module: crossing_pairs, self_crossings, walls_cross, signed_distance, circumradius."""
    return sys.modules[__name__]


def track_config(name: str, **overrides):
    """conf/track/<name>.yaml with some keys replaced."""
    return OmegaConf.merge(group_option("track", name), overrides)


@pytest.fixture(scope="session")
def track_yaml():
    """track_yaml("random", seed=3): the loaded conf/track YAML with some keys replaced."""
    return track_config


@pytest.fixture(scope="session")
def make_track():
    """Call a config's factory with its YAML values: make_track("random", seed=4).

    The factory is called directly (not through hydra.utils.instantiate, which wraps errors),
    so that tests see its TrackError; test_tracks_config.py covers instantiate itself.
    """

    def build(name, **overrides):
        cfg = OmegaConf.to_container(track_config(name, **overrides))
        return get_method(cfg.pop("_target_"))(**cfg)

    return build


@pytest.fixture(scope="session")
def circuits_dir() -> Path:
    if not SHARED.is_dir():
        pytest.skip(f"the shared real circuits are absent: {SHARED} (GPL data, not in the repo)")
    return SHARED


def _closed_segments(poly):
    p = np.asarray(poly, dtype=float)
    return p, np.roll(p, -1, axis=0)


def _x_overlaps(lo, hi):
    """All pairs (i, j), i != j, whose x intervals [lo, hi] overlap: a sweep over sorted lo.

    Of two overlapping intervals, the one starting later starts inside the other, so every
    pair is found once, from the interval that starts first.
    """
    order = np.argsort(lo, kind="stable")
    lo_sorted = lo[order]
    end = np.searchsorted(lo_sorted, hi[order], side="right")
    count = end - np.arange(len(lo)) - 1
    first = np.repeat(np.arange(len(lo)), count)
    second = first + 1 + np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
    return order[first], order[second]


def crossing_pairs(a1, a2, b1, b2, exclude=None):
    """All (i, j) with segment a1[i]-a2[i] meeting b1[j]-b2[j]; exclude(i, j) masks pairs out."""
    na = len(a1)
    start, stop = np.concatenate([a1, b1]), np.concatenate([a2, b2])
    i, j = _x_overlaps(np.minimum(start, stop)[:, 0], np.maximum(start, stop)[:, 0])
    # Keep pairs with one segment from each set, as (index in a, index in b).
    i, j = np.where(i < na, i, j), np.where(i < na, j, i)
    keep = (i < na) & (j >= na)
    i, j = i[keep], j[keep] - na
    if exclude is not None:
        keep = ~exclude(i, j)
        i, j = i[keep], j[keep]
    p, r = a1[i], a2[i] - a1[i]
    q, s = b1[j], b2[j] - b1[j]
    denom = r[:, 0] * s[:, 1] - r[:, 1] * s[:, 0]
    qp = q - p
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (qp[:, 0] * s[:, 1] - qp[:, 1] * s[:, 0]) / denom
        u = (qp[:, 0] * r[:, 1] - qp[:, 1] * r[:, 0]) / denom
    meet = (denom != 0) & (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)
    # Parallel pairs meet only when collinear and overlapping (in x, known; check y as well).
    collinear = (denom == 0) & (qp[:, 0] * r[:, 1] - qp[:, 1] * r[:, 0] == 0)
    y_meet = np.minimum(p[:, 1], p[:, 1] + r[:, 1]) <= np.maximum(q[:, 1], q[:, 1] + s[:, 1])
    y_meet &= np.minimum(q[:, 1], q[:, 1] + s[:, 1]) <= np.maximum(p[:, 1], p[:, 1] + r[:, 1])
    meet |= collinear & y_meet
    return sorted(zip(i[meet].tolist(), j[meet].tolist(), strict=True))


def self_crossings(poly):
    a1, a2 = _closed_segments(poly)
    n = len(a1)

    def adjacent(i, j):
        gap = np.abs(i - j)
        return (gap <= 1) | (gap == n - 1)

    return [(i, j) for i, j in crossing_pairs(a1, a2, a1, a2, exclude=adjacent) if i < j]


def walls_cross(p, q):
    return crossing_pairs(*_closed_segments(p), *_closed_segments(q))


def signed_distance(points, poly):
    """Signed distance of each point to the closed polyline (> 0 left), brute force."""
    a, b = _closed_segments(poly)
    (ax, ay), (dx, dy) = a.T, (b - a).T
    pts = np.asarray(points, dtype=float)
    out = []
    for lo in range(0, len(pts), 256):
        x, y = pts[lo : lo + 256, :1], pts[lo : lo + 256, 1:]
        t = np.clip(((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy), 0, 1)
        gx, gy = x - ax - t * dx, y - ay - t * dy
        k = np.argmin(gx * gx + gy * gy, axis=1)
        rows = np.arange(len(k))
        gx, gy = gx[rows, k], gy[rows, k]
        out.append(np.copysign(np.hypot(gx, gy), dx[k] * gy - dy[k] * gx))
    return np.concatenate(out)


def circumradius(poly):
    """Signed radius of the circle through each vertex and its two neighbours (> 0 = left)."""
    p = np.asarray(poly, dtype=float)
    a, b, c = np.roll(p, 1, 0), p, np.roll(p, -1, 0)
    ab, bc, ca = (np.hypot(*(u - v).T) for u, v in ((a, b), (b, c), (c, a)))
    cross = (b - a)[:, 0] * (c - b)[:, 1] - (b - a)[:, 1] * (c - b)[:, 0]
    with np.errstate(divide="ignore"):
        return ab * bc * ca / (2 * cross)
