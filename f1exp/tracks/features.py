"""Shape features of a track: what a driver meets on it, comparable between real and generated.

Measured on the Track as the car sees it (resampled, smoothed and wall-trimmed centerline and
widths):
- length: centerline length, m;
- width_min / width_median / width_max: full road width w_left + w_right over the vertices, m;
- min_radius: the tightest radius of curvature, m, of the centerline after a further periodic
  Gaussian smoothing of `smoothing` metres (curvature of a sampled polyline is the heading change
  between neighbouring segments over the arc between their midpoints: a second difference, which
  amplifies survey noise; smoothing over about the car's length measures the corner the car has
  to drive, not a kink between two vertices);
- longest_straight: the longest stretch, m, along which |curvature| stays below
  `straight_curvature` (1/m), wrapping across the start line.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from f1exp.tracks import geometry

FEATURES = (
    "length",
    "width_min",
    "width_median",
    "width_max",
    "min_radius",
    "longest_straight",
)


@dataclass(frozen=True)
class TrackFeatures:
    length: float
    width_min: float
    width_median: float
    width_max: float
    min_radius: float
    longest_straight: float

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


def curvature(centerline: np.ndarray, smoothing: float) -> tuple[np.ndarray, np.ndarray]:
    """(signed curvature at each vertex 1/m, arc length each vertex stands for m) of a closed
    polyline after periodic Gaussian smoothing of `smoothing` metres."""
    c = np.asarray(centerline, dtype=np.float64)
    step = geometry.cumulative_length(c)[-1] / len(c)
    c = geometry.smooth_closed(c, smoothing / step)
    d = np.roll(c, -1, axis=0) - c
    seg_len = np.hypot(*d.T)
    heading = np.arctan2(d[:, 1], d[:, 0])
    turn = geometry.wrap_angle(heading - np.roll(heading, 1))  # at vertex i, from segment i-1
    arc = 0.5 * (seg_len + np.roll(seg_len, 1))
    return turn / arc, arc


def longest_run(mask: np.ndarray, weights: np.ndarray) -> float:
    """Largest sum of `weights` over a contiguous run of True in a circular mask."""
    if mask.all():
        return float(np.sum(weights))
    if not mask.any():
        return 0.0
    start = int(np.argmin(mask))  # a False vertex: no run wraps past it
    m, w = np.roll(mask, -start), np.roll(weights, -start)
    cuts = np.flatnonzero(np.r_[True, m[1:] != m[:-1]])
    sums = np.add.reduceat(np.where(m, w, 0.0), cuts)
    return float(np.max(sums[m[cuts]]))


def measure(track, smoothing: float, straight_curvature: float) -> TrackFeatures:
    """The features of `track` (a f1exp.tracks.Track); settings as in the module docstring."""
    if smoothing < 0 or straight_curvature <= 0:
        raise ValueError(
            "need features.smoothing >= 0 and features.straight_curvature > 0, got "
            f"{smoothing}, {straight_curvature}"
        )
    kappa, arc = curvature(track.centerline, smoothing)
    width = np.asarray(track.w_left) + np.asarray(track.w_right)
    peak = float(np.max(np.abs(kappa)))
    return TrackFeatures(
        length=float(track.length),
        width_min=float(np.min(width)),
        width_median=float(np.median(width)),
        width_max=float(np.max(width)),
        min_radius=1.0 / peak if peak > 0 else float("inf"),
        longest_straight=longest_run(np.abs(kappa) < straight_curvature, arc),
    )
