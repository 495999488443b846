"""Racelines: the lap-time sum against hand-computed values, the file's errors, the speed profile
from curvature on a circle, and every real raceline inside the loaded walls."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hydra.utils import instantiate

from f1exp.config import compose
from f1exp.tracks import Raceline, TrackError, read_raceline

HEADER = ["# 17b4de0d", "# 603fd398", "# s_m; x_m; y_m; psi_rad; kappa_radpm; vx_mps; ax_mps2"]


def write(tmp_path, rows, name="Square_raceline.csv", header=HEADER):
    path = tmp_path / name
    path.write_text("\n".join(header + rows) + "\n")
    return path


def test_lap_time_of_a_hand_made_file(tmp_path):
    # A 10 m square at 2, 4, 2, 4 m/s, closed by repeating the first row (as the real files):
    # each side takes 10 x (1/2 + 1/4) / 2 = 3.75 s, the lap 15 s.
    rows = [
        "0.0; 0.0; 0.0; 0.0; 0.0; 2.0; 0.0",
        "10.0; 10.0; 0.0; 0.0; 0.0; 4.0; 0.0",
        "20.0; 10.0; 10.0; 0.0; 0.0; 2.0; 0.0",
        "30.0; 0.0; 10.0; 0.0; 0.0; 4.0; 0.0",
        "40.0; 0.0; 0.0; 0.0; 0.0; 2.0; 0.0",
    ]
    line = read_raceline(write(tmp_path, rows))
    assert len(line.xy) == 4 and line.length == pytest.approx(40.0)
    assert line.lap_time == pytest.approx(15.0)
    # Without the repeated row the loop is closed all the same.
    assert read_raceline(write(tmp_path, rows[:-1], "Open_raceline.csv")).lap_time == 15.0
    # Scaled by 1/4: lengths / 4, speeds / 2 (same accelerations), so the lap takes half as long.
    assert line.scaled(0.25).lap_time == pytest.approx(7.5)


@pytest.mark.parametrize(
    ("rows", "header", "message"),
    [
        (["0; 0; 0; 0; 0; 2; 0"], ["# s_m; x_m; y_m"], "vx_mps"),
        (["0; 0; 0; 0; 0; 2; 0", "1; 1; x; 0; 0; 2; 0"], HEADER, "line 5"),
        (["0; 0; 0; 0; 0; 2; 0", "1; 1; 0; 0; 0; 0.0; 0"], HEADER, "line 5"),
        (["0; 0; 0; 0; 0; 2; 0"], [], "line 1"),
    ],
)
def test_bad_files_name_the_file_and_line(tmp_path, rows, header, message):
    path = write(tmp_path, rows, header=header)
    with pytest.raises(TrackError, match=message) as err:
        read_raceline(path)
    assert str(path) in str(err.value)


def test_speed_profile_on_a_circle_is_the_lateral_limit():
    # On a circle of radius R the curvature is 1/R everywhere: v = sqrt(a_lat R), or the top speed.
    r, a_lat = 10.0, 4.0
    u = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    xy = r * np.stack([np.cos(u), np.sin(u)], axis=1)
    line = Raceline.from_path(xy, a_lat, acceleration=3.0, braking=3.0, top_speed=20.0)
    np.testing.assert_allclose(line.speed, math.sqrt(a_lat * r), rtol=1e-3)
    assert line.lap_time == pytest.approx(2 * np.pi * r / math.sqrt(a_lat * r), rel=1e-3)
    capped = Raceline.from_path(xy, a_lat, acceleration=3.0, braking=3.0, top_speed=5.0)
    np.testing.assert_allclose(capped.speed, 5.0)


def test_speed_profile_brakes_before_a_corner():
    # A straight of 40 m into a tight corner: the speed falls at the braking limit before it.
    straight = np.stack([np.linspace(0, 40, 161), np.zeros(161)], axis=1)[:-1]
    u = np.linspace(-np.pi / 2, np.pi / 2, 60, endpoint=False)
    corner = np.stack([40 + 2 * np.cos(u), 2 + 2 * np.sin(u)], axis=1)
    back = np.stack([np.linspace(40, 0, 161), np.full(161, 4.0)], axis=1)[:-1]
    u = np.linspace(np.pi / 2, 3 * np.pi / 2, 60, endpoint=False)
    xy = np.vstack([straight, corner, back, np.stack([2 * np.cos(u), 2 + 2 * np.sin(u)], 1)])
    line = Raceline.from_path(xy, 8.0, acceleration=4.0, braking=4.0, top_speed=100.0)
    apex = math.sqrt(8.0 * 2.0)
    assert line.speed[170] == pytest.approx(apex, rel=0.02)
    # 20 m before the corner: v^2 = apex^2 + 2 b d, to the resolution of the 0.25 m steps.
    assert line.speed[80] == pytest.approx(math.sqrt(apex**2 + 2 * 4.0 * 20.0), rel=0.02)
    assert np.all(np.abs(np.diff(line.speed**2)) <= 2 * 4.0 * 0.251 + 1e-9)


# Published lap times (sum of ds / v, REFERENCE.md) of three of the files.
PUBLISHED = {"Spielberg": 45.0, "Monza": 55.7, "Oschersleben": 35.8}


@pytest.mark.parametrize("name", sorted(PUBLISHED))
def test_real_raceline_lap_times(real_tracks, name):
    line = read_raceline(real_tracks / f"{name}_raceline.csv")
    assert line.lap_time == pytest.approx(PUBLISHED[name], abs=0.05)


def wall_distance(points: np.ndarray, wall: np.ndarray, reach: float = 3.0) -> np.ndarray:
    """Distance of each point to a closed polyline: brute force over the segments within `reach`
    of each block of 64 consecutive points (the nearest wall is never farther on a 2.2 m road)."""
    a, b = wall, np.roll(wall, -1, axis=0)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    out = np.empty(len(points))
    for start in range(0, len(points), 64):
        q = points[start : start + 64]
        near = np.all((lo <= q.max(axis=0) + reach) & (hi >= q.min(axis=0) - reach), axis=1)
        sa, d = a[near], (b - a)[near]
        rel = q[:, None, :] - sa[None]
        t = np.clip(np.sum(rel * d, axis=2) / np.sum(d * d, axis=1), 0.0, 1.0)
        out[start : start + 64] = np.min(np.hypot(*(rel - t[..., None] * d).transpose(2, 0, 1)), 1)
    return out


def test_every_real_raceline_clears_the_walls(real_tracks):
    """Every raceline point lies on the loaded road (track=circuit, the loader's defaults) at
    least the car's half-width from both walls; distances computed here, independently of the
    package's geometry. The minimum per circuit is printed (pytest -s)."""
    cfg = compose(["track=circuit", "track.name=_", f"track.folder={real_tracks}"])
    half_width = 0.5 * float(cfg.vehicle.width)
    names = sorted(p.name.removesuffix("_raceline.csv") for p in real_tracks.glob("*_raceline.csv"))
    assert len(names) == 21
    report, short = [], []
    for name in names:
        cfg.track.name = name
        track = instantiate(cfg.track)
        xy = track.raceline.xy
        assert np.all(track.contains(xy)), name
        to_left, to_right = wall_distance(xy, track.left_wall), wall_distance(xy, track.right_wall)
        clearance = float(min(to_left.min(), to_right.min()))
        report.append(f"{name} {clearance:.3f}")
        if clearance < half_width:
            short.append(name)
    print("raceline clearance to the walls (m):", ", ".join(report))
    assert not short, f"raceline closer than {half_width} m to a wall: {short}: {report}"
