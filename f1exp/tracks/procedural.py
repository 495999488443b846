"""Procedural tracks: an oval, and seeded random closed curves.

The random track is drawn as a curvature profile, the way a track designer thinks of it:
kappa(s) = 2 pi / L + a few random harmonics in arc length s, whose integral turns the heading by
exactly one lap. A first-harmonic heading correction found by Newton's method then closes the
position. Working in curvature bounds the radius of curvature directly and gives turns of both
signs wherever a harmonic pulls the curvature below zero. Shapes that turn too tightly, cross
themselves, lack a clear turn of either sign, or bring two parts of the road too close are
rejected and the next sub-seed is tried, so a seed always maps to the same track.
"""

from __future__ import annotations

import numpy as np

from f1exp.tracks import geometry
from f1exp.tracks.errors import TrackError
from f1exp.tracks.track import Track

# Newton's method for closing the loop: at most this many steps, until the gap is below this
# fraction of the lap length (it converges quadratically: 4-6 steps in practice).
_CLOSURE_ITERATIONS = 30
_CLOSURE_TOLERANCE = 1e-12


def _oval_point(s: np.ndarray, straight_length: float, radius: float) -> np.ndarray:
    """Point at arc length s on an oval run counter-clockwise from its bottom straight's middle."""
    a, r = straight_length, radius
    ends = np.cumsum([a / 2, np.pi * r, a, np.pi * r])
    piece = np.searchsorted(ends, s, side="right")
    u = s - np.concatenate([[0.0], ends])[piece]  # arc length into the current piece
    phi_right, phi_left = -np.pi / 2 + u / r, np.pi / 2 + u / r
    bottom, top = np.full_like(u, -r), np.full_like(u, r)
    x = [u, a / 2 + r * np.cos(phi_right), a / 2 - u, -a / 2 + r * np.cos(phi_left), u - a / 2]
    y = [bottom, r * np.sin(phi_right), top, r * np.sin(phi_left), bottom]
    return np.stack([np.choose(piece, x), np.choose(piece, y)], axis=1)


def oval(
    straight_length: float,
    radius: float,
    width: float,
    spacing: float,
    width_tolerance: float,
    gap_share: float,
    min_half_width: float,
    project_window: float,
) -> Track:
    """Two straights joined by semicircles of the centerline radius; s = 0 mid bottom straight.

    Defaults in conf/track/oval.yaml; width is the full road width, straight_length 0 gives a
    circle. Driven counter-clockwise.
    """
    if straight_length < 0 or radius <= 0 or width <= 0 or spacing <= 0:
        raise TrackError(
            "need track.straight_length >= 0 and track.radius, track.width, track.spacing > 0, "
            f"got {straight_length}, {radius}, {width}, {spacing}",
            "oval",
        )
    length = 2 * straight_length + 2 * np.pi * radius
    count = max(3, int(round(length / spacing)))
    centerline = _oval_point(np.arange(count) * (length / count), straight_length, radius)
    half = np.full(count, width / 2)
    return Track(
        "oval", centerline, half, half, width_tolerance, gap_share, min_half_width, project_window
    )


def _heading_profile(rng, length, harmonics, spread, samples):
    """Random periodic curvature on a loop of the given length: (s, base heading, curvature).

    kappa(s) = 2 pi / L + sum_k c_k cos(2 pi k s / L + phi_k), k = 2..harmonics, so the heading
    turns by exactly 2 pi per lap; the c_k are normal with a 1/k fall-off, scaled so that
    sum |c_k| = spread (the largest possible excursion of the curvature from its mean).
    """
    k = np.arange(2, harmonics + 1)
    c = rng.normal(0.0, 1.0, size=k.shape) / k
    c *= spread / np.sum(np.abs(c))
    phase = rng.uniform(0.0, 2 * np.pi, size=k.shape)
    s = np.arange(samples) * (length / samples)
    omega = 2 * np.pi / length
    arg = omega * k[None, :] * s[:, None] + phase[None, :]
    heading = omega * s + (np.sin(arg) - np.sin(phase)) @ (c / (omega * k))
    curvature = omega + np.cos(arg) @ c
    return s, heading, curvature


def close_loop(s, heading, curvature, length, basis=None):
    """Add a first-harmonic heading correction a sin(ws) + b (cos(ws) - 1) that closes the loop.

    `basis` = (two periodic heading corrections, their rates along s), each (2, samples),
    replaces that first harmonic (f1exp.tracks.circuit_generator bends only inside corners).

    The heading already returns to itself + 2 pi; the position closes when the integral of
    exp(i heading) over the lap vanishes. Newton's method on (a, b) with the analytic Jacobian
    (d/da of the integral is the integral of i exp(i heading) sin(ws)). Returns the closed
    (points, curvature), or None when Newton does not converge.
    """
    omega = 2 * np.pi / length
    ds = length / len(s)
    if basis is None:
        basis = np.stack([np.sin(omega * s), np.cos(omega * s) - 1.0])
        basis_rate = np.stack([omega * np.cos(omega * s), -omega * np.sin(omega * s)])
    else:
        basis, basis_rate = basis
    ab = np.zeros(2)
    for _ in range(_CLOSURE_ITERATIONS):
        direction = np.exp(1j * (heading + ab @ basis))
        gap = np.sum(direction) * ds  # the lap's periodic trapezoid sum: exact closure test
        if abs(gap) < _CLOSURE_TOLERANCE * length:
            step = np.concatenate([[0.0], np.cumsum(direction[:-1]) * ds])
            return np.stack([step.real, step.imag], axis=1), curvature + ab @ basis_rate
        jac = 1j * (basis * direction).sum(axis=1) * ds
        try:
            ab -= np.linalg.solve(np.stack([jac.real, jac.imag]), [gap.real, gap.imag])
        except np.linalg.LinAlgError:  # a singular Jacobian: this shape cannot be closed so
            return None
    return None


def _largest_turns(curvature: np.ndarray, ds: np.ndarray) -> tuple[float, float]:
    """Largest total heading change (radians) of one contiguous left and one right stretch."""
    left = curvature > 0
    if left.all() or not left.any():
        total = float(np.sum(np.abs(curvature) * ds))
        return (total, 0.0) if left.all() else (0.0, total)
    start = int(np.flatnonzero(left != np.roll(left, 1))[0])
    left, turn = np.roll(left, -start), np.roll(curvature * ds, -start)
    cuts = np.flatnonzero(np.r_[True, left[1:] != left[:-1]])
    runs = np.add.reduceat(turn, cuts)
    return float(np.max(runs, initial=0.0)), float(-np.min(runs, initial=0.0))


def too_close(centerline: np.ndarray, min_distance: float, min_arc: float) -> bool:
    """Whether two vertices more than min_arc apart along the loop are nearer than min_distance."""
    s = geometry.cumulative_length(centerline)
    i, j = geometry.close_pairs(centerline, min_distance).T
    gap = np.abs(s[i] - s[j])
    return bool(np.any(np.minimum(gap, s[-1] - gap) > min_arc))


def random_track(
    seed: int,
    length: float,
    width: float,
    min_radius: float,
    min_gap: float,
    min_turn: float,
    harmonics: int,
    curvature_spread: float,
    samples: int,
    spacing: float,
    max_tries: int,
    mirror_probability: float,
    width_tolerance: float,
    gap_share: float,
    min_half_width: float,
    project_window: float,
) -> Track:
    """A seeded random closed track (defaults and meanings in conf/track/random.yaml).

    Tries sub-seeds (seed, 0), (seed, 1), ... until a shape has radius of curvature >= min_radius
    everywhere, a left and a right stretch each turning at least `min_turn` radians, no
    self-crossing, and no two parts of the centerline (more than half a turn at min_radius apart
    along it) closer than width + min_gap. curvature_spread scales the random harmonics as a
    fraction of the curvature headroom 1/min_radius - 2 pi/length. With probability
    mirror_probability the shape is mirrored, so it runs clockwise.
    """
    if seed < 0:
        raise TrackError(f"track.seed must be >= 0, got {seed}", "random")
    if length <= 0 or width <= 0 or min_radius <= 0 or spacing <= 0 or harmonics < 2:
        raise TrackError(
            "need track.length, track.width, track.min_radius, track.spacing > 0 and "
            f"track.harmonics >= 2, got {length}, {width}, {min_radius}, {spacing}, {harmonics}",
            f"random(seed={seed})",
        )
    last_wall_error = ""
    headroom = 1.0 / min_radius - 2 * np.pi / length
    if headroom <= 0:
        raise TrackError(
            f"a loop of track.length={length} m is a circle of radius {length / (2 * np.pi):.2f} m "
            f"at most: it cannot keep every radius above track.min_radius={min_radius} m",
            f"random(seed={seed})",
        )
    for attempt in range(max_tries):
        rng = np.random.default_rng([seed, attempt])
        s, heading, curvature = _heading_profile(
            rng, length, harmonics, curvature_spread * headroom, samples
        )
        closed = close_loop(s, heading, curvature, length)
        if closed is None:
            continue
        points, curvature = closed
        if np.max(np.abs(curvature)) > 1.0 / min_radius or not geometry.is_simple(points):
            continue
        left_turn, right_turn = _largest_turns(curvature, np.full(len(s), length / len(s)))
        if min(left_turn, right_turn) < min_turn:
            continue
        if rng.uniform() < mirror_probability:
            points = points * [-1.0, 1.0]  # reflected in the y axis, it runs clockwise
        centerline, _ = geometry.resample_closed(points, spacing)
        if too_close(centerline, width + min_gap, np.pi * min_radius):
            continue
        half = np.full(len(centerline), width / 2)
        try:
            return Track(
                f"random(seed={seed})",
                centerline,
                half,
                half,
                width_tolerance,
                gap_share,
                min_half_width,
                project_window,
            )
        except TrackError as err:  # the walls did not fit: try the next sub-seed
            last_wall_error = f" (last wall error: {err.reason})"
            continue
    raise TrackError(
        f"no shape met min_radius={min_radius}, min_turn={min_turn}, min_gap={min_gap} in "
        f"{max_tries} tries{last_wall_error}: lower them or raise track.length or "
        "track.curvature_spread",
        f"random(seed={seed})",
    )
