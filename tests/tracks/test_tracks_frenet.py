"""Track.project / progress / pose_at against closed forms on a circle and an ellipse."""

from __future__ import annotations

import numpy as np
import pytest

from f1exp.tracks import Track

WIDTH_TOLERANCE, GAP_SHARE, MIN_HALF, WINDOW = 0.05, 0.4, 0.3, 3.0  # conf/track defaults
R = 10.0  # circle radius, m
N = 2000  # circle vertices


def circle_track(clockwise=False):
    angle = (-1 if clockwise else 1) * 2 * np.pi * np.arange(N) / N
    pts = R * np.stack([np.cos(angle), np.sin(angle)], 1)
    return Track("circle", pts, 1.0, 1.5, WIDTH_TOLERANCE, GAP_SHARE, MIN_HALF, WINDOW)


def ellipse_arc(a, b, t, steps=20000):
    """Arc length of (a cos u, b sin u) from u = 0 to t: composite Simpson's rule."""
    u = np.linspace(0.0, t, 2 * steps + 1)
    f = np.hypot(a * np.sin(u), b * np.cos(u))
    return (u[1] - u[0]) / 3 * (f[0] + f[-1] + 4 * f[1:-1:2].sum() + 2 * f[2:-1:2].sum())


def test_circle_projection_closed_form():
    track = circle_track()
    assert track.length == pytest.approx(2 * np.pi * R, rel=1e-5)
    rng = np.random.default_rng(0)
    phi = rng.uniform(0, 2 * np.pi, 200)
    r = R + rng.uniform(-0.9, 0.9, 200)
    q = r[:, None] * np.stack([np.cos(phi), np.sin(phi)], 1)
    s, lateral, heading = track.project(q)
    # s = R theta; inside a counter-clockwise circle is left: lateral = R - r; tangent phi + 90.
    # Off the centerline, a chord's normals are parallel where the circle's fan out: s differs
    # from R theta by up to |r - R| x half the angle per chord (pi / N).
    np.testing.assert_allclose(s, R * phi, atol=1e-4 + 0.9 * np.pi / N)
    np.testing.assert_allclose(lateral, R - r, atol=1e-4)
    np.testing.assert_allclose(np.cos(heading - phi - np.pi / 2), 1.0, atol=1e-8)
    for i in range(20):  # the single-point path agrees
        one = track.project(q[i])
        assert one == pytest.approx((s[i], lateral[i], heading[i]), abs=1e-9)


def test_clockwise_circle_signs():
    track = circle_track(clockwise=True)
    phi = np.array([0.3, 2.0, 4.0])
    q = (R - 0.5) * np.stack([np.cos(phi), np.sin(phi)], 1)
    s, lateral, heading = track.project(q)
    # Driving clockwise from (R, 0): s = R (2 pi - phi), the centre is on the right.
    np.testing.assert_allclose(s, R * (2 * np.pi - phi), atol=1e-4 + 0.5 * np.pi / N)
    np.testing.assert_allclose(lateral, -0.5, atol=1e-4)
    np.testing.assert_allclose(np.cos(heading - phi + np.pi / 2), 1.0, atol=1e-8)


def test_ellipse_projection_against_quadrature():
    a, b = 12.0, 6.0  # smallest radius of curvature b^2/a = 3 m > any offset used
    u = 2 * np.pi * np.arange(5000) / 5000
    track = Track(
        "ellipse", np.stack([a * np.cos(u), b * np.sin(u)], 1), 1, 1, 0.05, 0.4, 0.3, WINDOW
    )
    total = ellipse_arc(a, b, 2 * np.pi)
    assert track.length == pytest.approx(total, rel=1e-6)
    rng = np.random.default_rng(1)
    for t in rng.uniform(0, 2 * np.pi, 30):
        tangent = np.array([-a * np.sin(t), b * np.cos(t)])
        normal = np.array([-tangent[1], tangent[0]]) / np.hypot(*tangent)
        d = rng.uniform(-0.9, 0.9)
        s, lateral, heading = track.project(np.array([a * np.cos(t), b * np.sin(t)]) + d * normal)
        assert s == pytest.approx(ellipse_arc(a, b, t), abs=2e-3)
        assert lateral == pytest.approx(d, abs=1e-4)
        assert np.cos(heading - np.arctan2(tangent[1], tangent[0])) == pytest.approx(1, abs=1e-6)


def test_progress_wraps_around():
    track = circle_track()
    length = track.length
    assert track.progress(0.0) == 0.0
    assert track.progress(length / 4) == pytest.approx(0.25)
    assert track.progress(length) == pytest.approx(0.0)
    assert track.progress(-length / 4) == pytest.approx(0.75)
    assert track.progress(length + 1.0) == pytest.approx(1.0 / length)
    # Across the start line forwards and backwards, and the shorter way round the lap.
    assert track.delta_progress(length - 0.5, 0.3) == pytest.approx(0.8 / length)
    assert track.delta_progress(0.3, length - 0.5) == pytest.approx(-0.8 / length)
    assert track.delta_progress(0.0, 0.4 * length) == pytest.approx(0.4)
    assert track.delta_progress(0.0, 0.6 * length) == pytest.approx(-0.4)
    np.testing.assert_allclose(
        track.delta_progress([1.0, 2.0], [1.5, 1.0]), np.array([0.5, -1]) / length
    )


def test_start_line_crossing_through_projection():
    track = circle_track()
    before, after = (R * np.array([np.cos(a), np.sin(a)]) for a in (-0.01, 0.01))
    s0, s1 = track.project(before)[0], track.project(after)[0]
    assert s0 == pytest.approx(track.length - 0.01 * R, abs=1e-3)
    assert s1 == pytest.approx(0.01 * R, abs=1e-3)
    assert track.delta_progress(s0, s1) == pytest.approx(0.02 * R / track.length, abs=1e-4)
    assert track.delta_progress(s1, s0) == pytest.approx(-0.02 * R / track.length, abs=1e-4)


@pytest.mark.parametrize("direction", [1, -1])
def test_a_lap_sums_to_one(direction):
    track = circle_track()
    angle = direction * np.linspace(0, 2 * np.pi, 700) + 0.3
    path = (R + 0.4 * np.sin(5 * angle))[:, None] * np.stack([np.cos(angle), np.sin(angle)], 1)
    s = track.project(path)[0]
    assert np.sum(track.delta_progress(s[:-1], s[1:])) == pytest.approx(direction, abs=1e-9)


def test_pose_at_round_trip():
    track = circle_track()
    rng = np.random.default_rng(2)
    s = rng.uniform(-track.length, 2 * track.length, 300)
    lateral = rng.uniform(-1.4, 0.9, 300)
    pose = track.pose_at(s, lateral)
    assert pose.shape == (300, 3)
    s_back, lat_back, heading = track.project(pose[:, :2])
    gap = track.delta_progress(np.mod(s, track.length), s_back) * track.length
    # Exact inside a segment; near a vertex on the inner side the neighbour segment can be
    # nearer by at most lateral x the turn per vertex (2 pi / N).
    np.testing.assert_allclose(gap, 0.0, atol=1.5 * 2 * np.pi / N)
    np.testing.assert_allclose(lat_back, lateral, atol=1e-3)
    np.testing.assert_allclose(np.cos(pose[:, 2] - heading), 1.0, atol=1e-5)
    # On the centerline: the vertex itself, facing along the tangent.
    np.testing.assert_allclose(track.pose_at(0.0), [R, 0.0, np.pi / 2], atol=1e-9)
    heading = track.pose_at(track.length / 4)[2]
    assert abs(heading) == pytest.approx(np.pi, abs=1e-9)


def test_hint_matches_global_search_and_stays_local():
    track = circle_track()
    rng = np.random.default_rng(3)
    s_true = rng.uniform(0, track.length, 100)
    q = track.pose_at(s_true, rng.uniform(-1, 1, 100))[:, :2]
    hint = s_true + rng.uniform(-1, 1, 100)  # a step's worth of error
    np.testing.assert_allclose(track.project(q, hint=hint), track.project(q), atol=1e-12)
    for i in range(10):
        assert track.project(q[i], hint=hint[i]) == pytest.approx(track.project(q[i]), abs=1e-12)
    # A hint far from the point: the window's minimum is on its edge, so the search goes global.
    far = (s_true[0] + track.length / 2) % track.length
    assert track.project(q[0], hint=far) == pytest.approx(track.project(q[0]), abs=1e-12)


def test_widths_contains_and_bounds():
    track = circle_track()
    wl, wr = track.lateral_limits(np.array([0.0, 5.0]))
    np.testing.assert_allclose(wl, 1.0)
    np.testing.assert_allclose(wr, 1.5)
    # Left of a counter-clockwise circle is inside: walls at R - 1 and R + 1.5.
    np.testing.assert_allclose(np.hypot(*track.left_wall.T), R - 1.0, rtol=1e-5)
    np.testing.assert_allclose(np.hypot(*track.right_wall.T), R + 1.5, rtol=1e-5)
    radius = np.array([R - 1.1, R - 0.9, R, R + 1.4, R + 1.6])
    q = radius[:, None] * [[np.cos(1.0), np.sin(1.0)]]
    assert track.contains(q).tolist() == [False, True, True, True, False]
    np.testing.assert_allclose(track.bounds(), [-R - 1.5, -R - 1.5, R + 1.5, R + 1.5], rtol=1e-5)
    assert track.centerline.flags.writeable is False


def test_a_track_pickles():
    # Vector envs ship their tracks to worker processes.
    import pickle

    track = circle_track()
    copy = pickle.loads(pickle.dumps(track))
    q = np.array([3.0, 9.0])
    assert copy.project(q, hint=3.0) == track.project(q, hint=3.0)
    np.testing.assert_array_equal(copy.left_wall, track.left_wall)
