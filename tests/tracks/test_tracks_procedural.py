"""The oval against its closed form; random tracks against their promises."""

from __future__ import annotations

import numpy as np
import pytest

from f1exp.tracks import TrackError

SEEDS = [0, 1, 2, 5, 11, 42]


def test_oval_closed_form(make_track):
    a, r, width = 20.0, 5.0, 2.2  # conf/track/oval.yaml
    track = make_track("oval")
    assert track.length == pytest.approx(2 * a + 2 * np.pi * r, abs=1e-2)
    # Bottom straight, driven towards +x from its middle: s = x, left = +y.
    s, lateral, heading = track.project(np.array([[3.0, -r + 0.4], [-4.0, -r - 0.7]]))
    np.testing.assert_allclose(s, [3.0, track.length - 4.0], atol=1e-9)
    np.testing.assert_allclose(lateral, [0.4, -0.7], atol=1e-9)
    np.testing.assert_allclose(heading, 0.0, atol=1e-9)
    # On the right semicircle at angle phi from its centre (a/2, 0).
    phi = 0.5
    q = np.array([a / 2 + (r - 0.3) * np.cos(phi), (r - 0.3) * np.sin(phi)])
    s, lateral, heading = track.project(q)
    assert s == pytest.approx(a / 2 + r * (phi + np.pi / 2), abs=5e-3)
    sag = 0.25**2 / (8 * r)  # a chord of the 0.25 m spacing lies up to this far inside the arc
    assert lateral == pytest.approx(0.3, abs=sag + 1e-4)
    assert heading == pytest.approx(phi + np.pi / 2, abs=1e-3)  # the tangent of a left turn
    # Walls on the arcs: radius r -+ width / 2 about the arc's centre.
    right_half = track.left_wall[track.left_wall[:, 0] > a / 2 + 1e-6]
    np.testing.assert_allclose(
        np.hypot(right_half[:, 0] - a / 2, right_half[:, 1]), r - width / 2, rtol=1e-4
    )
    outer = track.right_wall[track.right_wall[:, 0] > a / 2 + 1e-6]
    np.testing.assert_allclose(np.hypot(outer[:, 0] - a / 2, outer[:, 1]), r + width / 2, rtol=1e-4)
    # Round trip on a straight is exact.
    pose = track.pose_at(2.0, -0.8)
    np.testing.assert_allclose(pose, [2.0, -r - 0.8, 0.0], atol=1e-12)


def test_oval_rejects_bad_sizes(make_track):
    with pytest.raises(TrackError, match="oval"):
        make_track("oval", radius=-1.0)


def _turn_runs(poly):
    """Total heading change of each maximal run of same-sign turning, over the closed loop."""
    d = np.roll(poly, -1, 0) - poly
    heading = np.arctan2(d[:, 1], d[:, 0])
    turn = (heading - np.roll(heading, 1) + np.pi) % (2 * np.pi) - np.pi
    start = np.flatnonzero(np.sign(turn) != np.sign(np.roll(turn, 1)))[0]
    turn = np.roll(turn, -start)
    runs, current = [], turn[0]
    for a, b in zip(turn[:-1], turn[1:], strict=True):
        if np.sign(a) == np.sign(b):
            current += b
        else:
            runs.append(current)
            current = b
    return np.array(runs + [current])


@pytest.fixture(scope="module")
def random_tracks(make_track):
    return {seed: make_track("random", seed=seed) for seed in SEEDS} | {
        "default": make_track("random")
    }


@pytest.mark.parametrize("key", SEEDS + ["default"])
def test_random_track_promises(random_tracks, check, track_yaml, key):
    cfg = track_yaml("random")
    track = random_tracks[key]
    c = track.centerline
    assert track.length == pytest.approx(cfg.length, rel=1e-3)
    # Clear turns of both signs.
    runs = _turn_runs(c)
    assert runs.max() >= cfg.min_turn * 0.98 and -runs.min() >= cfg.min_turn * 0.98
    # Radius of curvature (3-point circle) everywhere at least the minimum.
    assert np.min(np.abs(check.circumradius(c))) >= cfg.min_radius * 0.98
    # A simple curve with simple walls that stay apart and at half the width.
    assert check.self_crossings(c) == []
    for wall in (track.left_wall, track.right_wall):
        assert check.self_crossings(wall) == []
    assert check.walls_cross(track.left_wall, track.right_wall) == []
    np.testing.assert_allclose(check.signed_distance(track.left_wall, c), cfg.width / 2, rtol=1e-2)
    np.testing.assert_allclose(
        check.signed_distance(track.right_wall, c), -cfg.width / 2, rtol=1e-2
    )
    # Parts of the road more than half a tightest turn apart keep a gap.
    s = np.arange(len(c)) * track.length / len(c)
    along = np.abs(s[:, None] - s[None, :])
    along = np.minimum(along, track.length - along)
    apart = np.hypot(*(c[:, None] - c[None, :]).transpose(2, 0, 1))
    assert apart[along > np.pi * cfg.min_radius].min() >= cfg.width + cfg.min_gap - 1e-9


def test_random_track_is_deterministic(make_track, random_tracks):
    again = make_track("random", seed=SEEDS[1])
    np.testing.assert_array_equal(again.centerline, random_tracks[SEEDS[1]].centerline)
    np.testing.assert_array_equal(again.left_wall, random_tracks[SEEDS[1]].left_wall)
    shapes = [random_tracks[k].centerline for k in SEEDS]
    for i in range(len(shapes)):
        for j in range(i):
            assert shapes[i].shape != shapes[j].shape or not np.allclose(shapes[i], shapes[j])


def test_random_track_options(make_track, random_tracks):
    longer = make_track("random", seed=1, length=120.0, width=1.6)
    assert longer.length == pytest.approx(120.0, rel=1e-3)
    np.testing.assert_allclose(longer.w_left, 0.8)
    # Both directions of travel occur over seeds (mirror_probability 0.5).
    areas = []
    for track in random_tracks.values():
        (x, y), (xn, yn) = track.centerline.T, np.roll(track.centerline, -1, 0).T
        areas.append(np.sum(x * yn - xn * y))  # twice the shoelace area: > 0 counter-clockwise
    assert min(areas) < 0 < max(areas)


def test_random_track_impossible_constraints_fail_clearly(make_track):
    # A loop of 80 m is at most a circle of radius 12.7 m: no radius can stay above 20 m.
    with pytest.raises(TrackError, match=r"random\(seed=0\).*min_radius=20"):
        make_track("random", seed=0, min_radius=20.0)
    # Turns of 3 rad each way cannot both fit under these limits: the tries run out.
    with pytest.raises(TrackError, match=r"random\(seed=0\).*in 5 tries"):
        make_track("random", seed=0, min_turn=3.0, max_tries=5)
    with pytest.raises(TrackError, match="harmonics"):
        make_track("random", harmonics=1)


def test_default_training_track_has_s_bends(random_tracks, track_yaml):
    # conf/track/random.yaml promises two clear turns of each sign on the default seed.
    runs = _turn_runs(random_tracks["default"].centerline)
    clear = runs[np.abs(runs) >= track_yaml("random").min_turn]
    assert (clear > 0).sum() >= 2 and (clear < 0).sum() >= 2
