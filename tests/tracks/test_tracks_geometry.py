"""f1exp.tracks.geometry against hand-computed cases and an independent O(n^2) checker."""

from __future__ import annotations

import numpy as np
import pytest

from f1exp.tracks import geometry

SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])  # counter-clockwise


@pytest.mark.parametrize(
    ("p1", "p2", "q1", "q2", "meet"),
    [
        ((0, 0), (2, 2), (0, 2), (2, 0), True),  # an X
        ((0, 0), (2, 0), (1, 0), (1, 3), True),  # a T: touching counts
        ((0, 0), (2, 0), (0, 1), (2, 1), False),  # parallel
        ((0, 0), (2, 0), (1, 0), (3, 0), True),  # collinear, overlapping
        ((0, 0), (1, 0), (2, 0), (3, 0), False),  # collinear, apart
        ((0, 0), (1, 1), (2, 0), (1.6, 0.9), False),  # the lines meet outside the segments
    ],
)
def test_segments_intersect_hand_cases(p1, p2, q1, q2, meet):
    args = [np.array(v, dtype=float) for v in (p1, p2, q1, q2)]
    assert bool(geometry.segments_intersect(*args)) is meet
    assert bool(geometry.segments_intersect(*args[2:], *args[:2])) is meet


def test_simple_and_crossing_polygons():
    assert geometry.is_simple(SQUARE)
    bowtie = np.array([[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]])
    assert not geometry.is_simple(bowtie)
    assert geometry.self_intersections(bowtie).tolist() == [[0, 2]]
    # Open: the same vertices without the closing segment do not cross.
    assert geometry.is_simple(SQUARE, closed=False)


def test_self_intersections_match_brute_force_on_random_polygons(check):
    rng = np.random.default_rng(0)
    for _ in range(20):
        poly = rng.uniform(0, 10, size=(rng.integers(5, 40), 2))
        found = {tuple(p) for p in geometry.self_intersections(poly).tolist()}
        expected = {tuple(sorted(map(int, p))) for p in check.self_crossings(poly)}
        assert found == expected


def test_polylines_cross_matches_brute_force(check):
    rng = np.random.default_rng(1)
    for _ in range(20):
        p, q = rng.uniform(0, 10, size=(15, 2)), rng.uniform(0, 10, size=(12, 2))
        found = {tuple(v) for v in geometry.polylines_cross(p, q).tolist()}
        assert found == {(int(i), int(j)) for i, j in check.walls_cross(p, q)}
    # Two nested squares never meet.
    assert len(geometry.polylines_cross(SQUARE, 0.5 + 0.25 * (SQUARE - 0.5))) == 0


def test_nearest_on_segments_signed_distance(check):
    a, b = geometry.segments(SQUARE)
    points = np.array([[0.5, 0.2], [2.0, 0.5], [1.5, 1.5], [0.5, -0.25]])
    k, t, dist = geometry.nearest_on_segments(points, a, b)
    # Inside a counter-clockwise loop is to the left of every edge: positive.
    np.testing.assert_allclose(dist, [0.2, -1.0, -np.sqrt(0.5), -0.25])
    assert k[0] == 0 and t[0] == pytest.approx(0.5)
    assert k[1] == 1 and t[1] == pytest.approx(0.5)
    rng = np.random.default_rng(2)
    poly = np.stack([np.cos(np.linspace(0, 6, 30)), np.sin(np.linspace(0, 6, 30))], 1) * 3
    q = rng.uniform(-4, 4, size=(50, 2))
    np.testing.assert_allclose(
        geometry.nearest_on_segments(q, *geometry.segments(poly))[2], check.signed_distance(q, poly)
    )


def test_point_in_polygon_l_shape():
    l_shape = np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], dtype=float)
    q = np.array([[0.5, 0.5], [1.5, 0.5], [0.5, 1.5], [1.5, 1.5], [3.0, 0.5], [-0.1, 1.0]])
    assert geometry.point_in_polygon(q, l_shape).tolist() == [True, True, True, False, False, False]


def test_lengths_and_areas():
    np.testing.assert_allclose(geometry.cumulative_length(SQUARE), [0, 1, 2, 3, 4])
    assert geometry.signed_area(SQUARE) == pytest.approx(1.0)
    assert geometry.signed_area(SQUARE[::-1]) == pytest.approx(-1.0)


def test_resample_closed_square():
    points, where = geometry.resample_closed(SQUARE, 0.1)
    assert len(points) == 40
    np.testing.assert_allclose(points[:11, 0], np.arange(11) * 0.1, atol=1e-12)
    np.testing.assert_allclose(where[:11], np.arange(11) * 0.1, atol=1e-12)
    np.testing.assert_allclose(points[10], [1.0, 0.0], atol=1e-12)  # a corner
    # Carried data: a value rising 0, 1, 2, 3 along the vertices, read at fractional indices.
    np.testing.assert_allclose(geometry.interp_closed([0, 1, 2, 3], where)[:10], where[:10])
    assert geometry.interp_closed([0, 1, 2, 3], np.array([3.5]))[0] == pytest.approx(1.5)


def test_smooth_closed_shrinks_a_circle_by_the_gaussian_gain():
    n, radius, sigma = 64, 5.0, 3.0
    angle = 2 * np.pi * np.arange(n) / n
    circle = radius * np.stack([np.cos(angle), np.sin(angle)], 1) + [2.0, -1.0]
    smooth = geometry.smooth_closed(circle, sigma)
    # A circle is the first Fourier mode; the Gaussian's transform there is exp(-2 pi^2 s^2 / n^2).
    gain = np.exp(-2 * np.pi**2 * sigma**2 / n**2)
    np.testing.assert_allclose(np.hypot(*(smooth - [2.0, -1.0]).T), radius * gain, rtol=1e-12)
    np.testing.assert_allclose(geometry.smooth_closed(circle, 0.0), circle)


def test_vertex_normals_point_left():
    normals = geometry.vertex_normals(SQUARE * 2)
    np.testing.assert_allclose(normals[0], [np.sqrt(0.5), np.sqrt(0.5)])  # corner bisector
    np.testing.assert_allclose(np.hypot(*normals.T), 1.0)
