"""Seeded random circuits shaped like real ones: a main straight, corners, a hairpin.

The real circuits (features measured by f1exp.tracks.features) are 260-554 m long at F1TENTH
scale, 2.2 m wide, with a tightest corner of 0.5-2.4 m radius and a longest straight of
33-107 m (experiments/results/track_features.txt). A harmonic curvature profile (track=random)
has neither long straights nor isolated hairpins, so this generator lays the curvature out as
a designer does: per seed it draws a lap length, a road width, the hairpin's radius and the main
straight's length from configured ranges, then corners (radius, angle, left or right) joined by
short straights until the lap is full. The left turns are scaled so the heading turns by exactly
one lap, the profile is smoothed (corner entries ease in like clothoids), and the position is
closed by Newton's method on a heading correction that acts only inside the corners (weighted
by |curvature|), so straights stay straight. Shapes that cross themselves, bring two parts of
the road too close, turn tighter than `min_radius` or have no room for their walls are rejected
and the next sub-seed is tried: a seed always maps to the same circuit.
"""

from __future__ import annotations

import numpy as np

from f1exp.tracks import geometry
from f1exp.tracks.errors import TrackError
from f1exp.tracks.procedural import close_loop, too_close
from f1exp.tracks.track import Track


def _check_range(name: str, value, low_bound: float = 0.0) -> tuple[float, float]:
    """A [low, high] pair with low_bound < low <= high, or a TrackError naming track.<name>."""
    try:
        low, high = (float(v) for v in value)
    except (TypeError, ValueError):
        raise TrackError(f"track.{name} must be [low, high], got {value!r}", "generator") from None
    if not (low_bound < low <= high and np.isfinite(high)):
        raise TrackError(
            f"track.{name} must be [low, high] with {low_bound} < low <= high, got {value!r}",
            "generator",
        )
    return low, high


def _layout(rng, length, hairpin_radius, straight, corner_radius, corner_angle, hairpin_angle,
            short_straight, left_share):  # fmt: skip
    """Piecewise-constant curvature as (segment lengths, curvatures), or None if it cannot fit.

    The main straight comes first (s = 0 on it), the hairpin at a random place among the
    corners. Left angles are scaled so the signed angles sum to 2 pi."""
    corners = []  # (radius, signed angle)
    used = straight
    while used < length:
        r = float(np.exp(rng.uniform(*np.log(corner_radius))))
        angle = float(rng.uniform(*corner_angle))
        sign = 1.0 if rng.uniform() < left_share else -1.0
        corners.append([r, sign * angle])
        used += r * angle + 0.5 * (short_straight[0] + short_straight[1])
    hairpin = int(rng.integers(len(corners)))
    corners[hairpin] = [hairpin_radius, float(rng.uniform(*hairpin_angle))]
    angles = np.array([a for _, a in corners])
    radii = np.array([r for r, _ in corners])
    left, right = angles[angles > 0].sum(), -angles[angles < 0].sum()
    if left <= 0:
        return None
    angles[angles > 0] *= (2 * np.pi + right) / left  # one lap of heading, exactly
    arcs = radii * np.abs(angles)
    gaps = rng.uniform(*short_straight, size=len(corners))
    room = length - straight - arcs.sum()
    if room <= 0:
        return None
    gaps *= room / gaps.sum()  # the short straights take what the corners leave
    if gaps.max() > straight:  # the main straight must stay the longest
        return None
    seg_len = np.concatenate([[straight], np.column_stack([arcs, gaps]).ravel()])
    seg_kappa = np.concatenate([[0.0], np.column_stack([angles / arcs, 0 * gaps]).ravel()])
    return seg_len, seg_kappa


def _profile(seg_len, seg_kappa, length, samples, transition):
    """Curvature sampled at `samples` points of the lap, smoothed over `transition` metres."""
    ds = length / samples
    s = np.arange(samples) * ds
    ends = np.cumsum(seg_len)
    kappa = seg_kappa[np.minimum(np.searchsorted(ends, s, side="right"), len(seg_len) - 1)]
    # periodic Gaussian smoothing preserves the integral: still exactly one lap of heading
    f = np.fft.rfftfreq(samples, d=ds)
    kappa = np.fft.irfft(np.fft.rfft(kappa) * np.exp(-2 * np.pi**2 * transition**2 * f**2), samples)
    kappa += 2 * np.pi / length - kappa.mean()  # the sampled sum to exactly 2 pi
    return s, kappa


def _corner_basis(s, kappa, length):
    """Heading corrections g1, g2 (and their rates) that bend only where the road curves:
    g' = w (cos ws - mean), w = |kappa| normalised, so g is periodic and zero-rate on straights."""
    ds = length / len(s)
    omega = 2 * np.pi / length
    w = np.abs(kappa) / np.mean(np.abs(kappa))
    rates = []
    for wave in (np.cos(omega * s), np.sin(omega * s)):
        rate = w * (wave - np.sum(w * wave) / np.sum(w))
        rates.append(omega * rate)
    rate = np.stack(rates)
    basis = np.concatenate([np.zeros((2, 1)), np.cumsum(rate[:, :-1], axis=1) * ds], axis=1)
    return basis, rate


def random_circuit(
    seed: int,
    length: list,
    width: list,
    hairpin_radius: list,
    main_straight: list,
    corner_radius: list,
    corner_angle: list,
    hairpin_angle: list,
    short_straight: list,
    left_share: float,
    min_radius: float,
    min_gap: float,
    neighbour_arc: float,
    transition: float,
    sample_spacing: float,
    spacing: float,
    max_tries: int,
    mirror_probability: float,
    width_tolerance: float,
    gap_share: float,
    min_half_width: float,
    project_window: float,
) -> Track:
    """A seeded random circuit (ranges [low, high] and meanings in conf/track/generator.yaml)."""
    if not (isinstance(seed, (int, np.integer)) and seed >= 0):
        raise TrackError(f"track.seed must be an integer >= 0, got {seed!r}", "generator")
    ranges = {
        name: _check_range(name, value)
        for name, value in (
            ("length", length), ("width", width), ("hairpin_radius", hairpin_radius),
            ("main_straight", main_straight), ("corner_radius", corner_radius),
            ("corner_angle", corner_angle), ("hairpin_angle", hairpin_angle),
        )
    }  # fmt: skip
    ranges["short_straight"] = _check_range("short_straight", short_straight, low_bound=-1e-300)
    if not 0 < left_share <= 1:
        raise TrackError(f"track.left_share must be in (0, 1], got {left_share}", "generator")
    if min_radius <= 0 or min_radius > ranges["hairpin_radius"][0]:
        raise TrackError(
            f"track.min_radius must be in (0, hairpin_radius low], got {min_radius}", "generator"
        )
    name = f"generator(seed={seed})"
    last_wall_error = ""
    for attempt in range(max_tries):
        rng = np.random.default_rng([seed, attempt])
        lap = float(rng.uniform(*ranges["length"]))
        road = float(rng.uniform(*ranges["width"]))
        hairpin = float(np.exp(rng.uniform(*np.log(ranges["hairpin_radius"]))))
        straight = float(rng.uniform(*ranges["main_straight"]))
        layout = _layout(
            rng, lap, hairpin, straight, ranges["corner_radius"], ranges["corner_angle"],
            ranges["hairpin_angle"], ranges["short_straight"], left_share,
        )  # fmt: skip
        if layout is None:
            continue
        samples = int(round(lap / sample_spacing))
        s, kappa = _profile(*layout, lap, samples, transition)
        heading = np.concatenate([[0.0], np.cumsum(0.5 * (kappa[1:] + kappa[:-1]))]) * (
            lap / samples
        )
        closed = close_loop(s, heading, kappa, lap, basis=_corner_basis(s, kappa, lap))
        if closed is None:
            continue
        points, kappa = closed
        if np.max(np.abs(kappa)) > 1.0 / min_radius or not geometry.is_simple(points):
            continue
        if rng.uniform() < mirror_probability:
            points = points * [-1.0, 1.0]  # reflected in the y axis, it runs clockwise
        centerline, _ = geometry.resample_closed(points, spacing)
        if too_close(centerline, road + min_gap, neighbour_arc):
            continue
        half = np.full(len(centerline), road / 2)
        try:
            return Track(name, centerline, half, half, width_tolerance, gap_share,
                         min_half_width, project_window)  # fmt: skip
        except TrackError as err:  # the walls did not fit: try the next sub-seed
            last_wall_error = f" (last wall error: {err.reason})"
    raise TrackError(
        f"no circuit met min_radius={min_radius}, min_gap={min_gap} in {max_tries} tries"
        f"{last_wall_error}: widen the ranges or raise track.max_tries",
        name,
    )
