"""CSV loading: all 23 real circuits give valid walls; every bad input names file and line."""

from __future__ import annotations

import numpy as np
import pytest

from f1exp.tracks import TrackError

CIRCUITS = (
    "Austin BrandsHatch Budapest Catalunya Hockenheim IMS Melbourne MexicoCity Montreal Monza "
    "MoscowRaceway Nuerburgring Oschersleben Sakhir SaoPaulo Sepang Shanghai Silverstone Sochi "
    "Spa Spielberg YasMarina Zandvoort"
).split()
HEADER = "# x_m, y_m, w_tr_right_m, w_tr_left_m"


def read_raw(path):
    """The file's rows, parsed here with numpy, independently of the loader."""
    return np.loadtxt(path, delimiter=",", comments="#")


def test_there_are_23_circuits(circuits_dir):
    assert sorted(p.name for p in circuits_dir.glob("*_centerline.csv")) == sorted(
        f"{name}_centerline.csv" for name in CIRCUITS
    )


@pytest.mark.parametrize("name", CIRCUITS)
def test_real_circuit_has_valid_walls(circuits_dir, make_track, check, name):
    path = circuits_dir / f"{name}_centerline.csv"
    track = make_track("csv", path=str(path))
    raw = read_raw(path)
    c, left, right = track.centerline, track.left_wall, track.right_wall
    assert track.name == name
    # Close to the surveyed line: length within 2 %, every raw point within 0.6 m of it (the
    # 1.0 m smoothing, which TUMFTM's racelines need, moves the tightest hairpins' apexes by up
    # to 0.52 m; Shanghai), and most of them within 0.1 m.
    raw_length = np.sum(np.hypot(*(np.roll(raw[:, :2], -1, 0) - raw[:, :2]).T))
    assert track.length == pytest.approx(raw_length, rel=0.02)
    off = np.abs(check.signed_distance(raw[:, :2], c))
    assert off.max() < 0.6 and np.mean(off < 0.1) > 0.75
    # Walls: each simple, not crossing the other, each on its own side.
    assert check.self_crossings(left) == []
    assert check.self_crossings(right) == []
    assert check.walls_cross(left, right) == []
    assert np.all(check.signed_distance(left, c) > 0)
    assert np.all(check.signed_distance(right, c) < 0)
    # Widths are the file's, except where another part of the track is near along the normal
    # (a hairpin's legs): there a side narrows to keep a divider, on a small part of the lap.
    nominal_left, nominal_right = raw[0, 3], raw[0, 2]
    narrowed = (track.w_left < nominal_left - 1e-9) | (track.w_right < nominal_right - 1e-9)
    assert narrowed.mean() < 0.1
    assert track.w_left.min() > 0.5 * nominal_left and track.w_right.min() > 0.5 * nominal_right
    # The road is nowhere narrower than those widths (up to the 5 % allowance at trimmed
    # corners): the walls bound the union of the discs of half-width radius about the centerline.
    to_left = np.abs(check.signed_distance(c, left))
    to_right = np.abs(check.signed_distance(c, right))
    assert np.all(to_left >= 0.95 * track.w_left) and np.all(to_right >= 0.95 * track.w_right)
    # Where the centerline bends gently (radius > twice the half-width over 2 m either side)
    # and keeps its width, the walls are at that width.
    gentle = (np.abs(check.circumradius(c)) > 2 * nominal_left) & ~narrowed
    reach = int(2.0 / (track.length / len(c)))
    gentle = np.all([np.roll(gentle, k) for k in range(-reach, reach + 1)], axis=0)
    assert gentle.mean() > 0.5
    np.testing.assert_allclose(to_left[gentle], nominal_left, rtol=0.02)
    np.testing.assert_allclose(to_right[gentle], nominal_right, rtol=0.02)


def full_smoothing() -> float:
    from f1exp.config import group_option

    return float(group_option("track", "csv", "track.path=x").smoothing)


def test_scale_multiplies_lengths_and_widths(circuits_dir, make_track):
    path = str(circuits_dir / "Oschersleben_centerline.csv")
    # Smoothing is in metres of the scaled track: halve it too for the same shape at half size.
    full = make_track("csv", path=path)
    half = make_track("csv", path=path, scale=0.5, smoothing=0.5 * full_smoothing())
    assert half.length == pytest.approx(0.5 * full.length, rel=0.01)
    np.testing.assert_allclose(half.w_left, 0.55)


def circle_rows(n=60, radius=10.0, w_right=1.1, w_left=1.1):
    angle = 2 * np.pi * np.arange(n) / n
    return [f"{radius * np.cos(a)}, {radius * np.sin(a)}, {w_right}, {w_left}" for a in angle]


def write(tmp_path, lines, name="track.csv"):
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n")
    return str(path)


def test_synthetic_circle_loads(tmp_path, make_track):
    path = write(tmp_path, [HEADER] + circle_rows(w_right=0.5, w_left=1.5))
    track = make_track("csv", path=path, smoothing=0.4)
    # 60 chords of a radius-10 circle, smoothed by 0.4 m: the length is 2 pi 10 to 0.5 %.
    assert track.length == pytest.approx(2 * np.pi * 10, rel=5e-3)
    np.testing.assert_allclose(track.w_left, 1.5)
    np.testing.assert_allclose(track.w_right, 0.5)
    # Columns listed in another order in the header are read by name.
    swapped = ["# x_m, y_m, w_tr_left_m, w_tr_right_m"] + circle_rows(w_right=1.5, w_left=0.5)
    track = make_track("csv", path=write(tmp_path, swapped, "swapped.csv"))
    np.testing.assert_allclose(track.w_left, 1.5)
    # A repeated closing row, blank lines and comments change nothing.
    rows = circle_rows()
    closed = [HEADER, "# a comment", ""] + rows + [rows[0]]
    a = make_track("csv", path=write(tmp_path, closed, "closed.csv"))
    b = make_track("csv", path=write(tmp_path, [HEADER] + rows, "open.csv"))
    np.testing.assert_array_equal(a.centerline, b.centerline)


def bad(tmp_path, make_track, lines, **overrides):
    path = write(tmp_path, lines)
    with pytest.raises(TrackError) as err:
        make_track("csv", path=path, **overrides)
    assert path in str(err.value)
    return str(err.value)


def test_missing_file(tmp_path, make_track):
    path = str(tmp_path / "nowhere.csv")
    with pytest.raises(TrackError, match="nowhere.csv"):
        make_track("csv", path=path)


def test_wrong_column_count_names_the_line(tmp_path, make_track):
    rows = circle_rows()
    rows[3] = "1.0, 2.0, 1.1"  # file line 5 (after the header)
    assert "line 5:" in bad(tmp_path, make_track, [HEADER] + rows)


def test_non_numeric_and_nan_cells_name_the_line(tmp_path, make_track):
    rows = circle_rows()
    rows[5] = "1.0, abc, 1.1, 1.1"
    message = bad(tmp_path, make_track, [HEADER] + rows)
    assert "line 7:" in message and "abc" in message and "y_m" in message
    rows = circle_rows()
    rows[0] = "nan, 0.0, 1.1, 1.1"
    assert "line 2:" in bad(tmp_path, make_track, [HEADER] + rows)


def test_non_positive_widths_name_the_line(tmp_path, make_track):
    rows = circle_rows()
    rows[2] = "10.0, 3.0, 0.0, 1.1"
    assert "line 4:" in bad(tmp_path, make_track, [HEADER] + rows)
    rows = circle_rows()
    rows[4] = "10.0, 3.0, 1.1, -0.2"
    message = bad(tmp_path, make_track, [HEADER] + rows)
    assert "line 6:" in message and "w_tr_left_m" in message


def test_too_few_points(tmp_path, make_track):
    assert "9 centerline points" in bad(tmp_path, make_track, [HEADER] + circle_rows(n=9))


def test_wrong_header(tmp_path, make_track):
    lines = ["# x_m, y_m, width_right, width_left"] + circle_rows()
    assert "line 1:" in bad(tmp_path, make_track, lines)


def test_self_crossing_centerline_names_the_line(tmp_path, make_track):
    # A figure eight (x, y) = (10 sin t, 5 sin 2t) with t offset by half a step, so the crossing
    # at the origin falls inside the segments from row 49 to 50 (file lines 51-52) and 99 to 0.
    t = 2 * np.pi * (np.arange(100) + 0.5) / 100
    rows = [f"{10 * np.sin(u)}, {5 * np.sin(2 * u)}, 1.1, 1.1" for u in t]
    message = bad(tmp_path, make_track, [HEADER] + rows)
    assert "crosses itself" in message and "line 51:" in message


def test_road_squeezed_by_another_part_names_a_line(tmp_path, make_track):
    # A stadium whose two 20 m straights run 0.5 m apart: 1.1 m half-widths cannot fit between
    # them, and even the narrowed sides (gap_share x 0.5 = 0.2 m) fall below min_half_width.
    straight = np.linspace(0, 20, 100, endpoint=False)
    turn = np.linspace(-np.pi / 2, np.pi / 2, 8, endpoint=False)
    xs = np.concatenate([straight, 20 + 0.25 * np.cos(turn), 20 - straight, -0.25 * np.cos(turn)])
    ys = np.concatenate(
        [np.full(100, -0.25), 0.25 * np.sin(turn), np.full(100, 0.25), -0.25 * np.sin(turn)]
    )
    rows = [f"{a}, {b}, 1.1, 1.1" for a, b in zip(xs, ys, strict=True)]
    message = bad(tmp_path, make_track, [HEADER] + rows)
    assert "narrows to" in message and "line " in message


def test_bad_scale(tmp_path, make_track):
    assert "track.scale" in bad(tmp_path, make_track, [HEADER] + circle_rows(), scale=0.0)
