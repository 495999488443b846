"""The planar caster's culling (chunks nearest first, occluded chunks skipped, shared vertex
bearings, fmod-free angle wrap) against the plain loop over every segment: the same scans, bit
for bit."""

import math

import numba
import numpy as np
import pytest
from hydra.utils import instantiate

from f1exp.config import group_option
from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.planar_rays import PlanarRayCaster, _wrap_pi

TWO_PI = 2.0 * math.pi


@numba.njit(error_model="numpy")
def plain_cast(start, end, normal, reach2, px, py, c, s, cos_b, sin_b, inv_inc, shift,
               tolerance, out):  # fmt: skip
    """The caster's kernel before culling: every segment, bearings from atan2 at both ends."""
    beams = out.shape[0]
    for k in range(start.shape[0]):
        ax, ay = start[k, 0] - px, start[k, 1] - py
        if ax * normal[k, 0] + ay * normal[k, 1] <= 0.0 or ax * ax + ay * ay >= reach2[k]:
            continue
        j = end[k]
        bx, by = start[j, 0] - px, start[j, 1] - py
        bearing_a = math.atan2(ay * c - ax * s, ax * c + ay * s)
        bearing_b = math.atan2(by * c - bx * s, bx * c + by * s)
        sweep = (bearing_b - bearing_a + math.pi) % TWO_PI - math.pi
        low = bearing_a if sweep >= 0.0 else bearing_a + sweep
        high = low + abs(sweep)
        ex, ey = bx - ax, by - ay
        ex_s, ey_s = ex * c + ey * s, ey * c - ex * s
        a_cross_e = ax * ey - ay * ex
        for wrap in (0.0, -TWO_PI, TWO_PI):
            first = max(int(math.ceil((low + wrap) * inv_inc + (shift - tolerance))), 0)
            last = min(int(math.floor((high + wrap) * inv_inc + (shift + tolerance))), beams - 1)
            for i in range(first, last + 1):
                t = a_cross_e / (cos_b[i] * ey_s - sin_b[i] * ex_s)
                if t > 0.0 and t < out[i]:
                    out[i] = t


def plain(rays: PlanarRayCaster, pose) -> np.ndarray:
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    lidar, seg = rays.lidar, rays.segments
    out = np.full(lidar.beams, lidar.max_range)
    plain_cast(
        np.ascontiguousarray(seg[:, :2]), rays.end, np.ascontiguousarray(seg[:, 2:4]),
        np.ascontiguousarray(seg[:, 4]), x + lidar.offset * c, y + lidar.offset * s, c, s,
        rays._dirs[0], rays._dirs[1], rays._inv_inc, rays._shift, rays.beam_tolerance, out,
    )  # fmt: skip
    return out


def lidar(**changes) -> LidarSensor:
    fields = dict(beams=1080, fov=4.7, max_range=30.0, min_range=0.0, noise_std=0.0, offset=0.275)
    return LidarSensor(**{**fields, **changes})


def spielberg(real_tracks):
    cfg = group_option("track", "csv")
    cfg.path = str(real_tracks / "Spielberg_centerline.csv")
    return instantiate(cfg)


def check_scans(track, sensor, count, rng):
    rays = PlanarRayCaster([track.left_wall, track.right_wall], sensor)
    s = rng.uniform(0.0, track.length, count)
    lateral = rng.uniform(-1.0, 1.0, count) * np.minimum(track.w_left.min(), track.w_right.min())
    poses = track.pose_at(s, lateral)
    poses[:, 2] += rng.uniform(-np.pi, np.pi, count)  # any heading, backwards too
    hits = 0
    for pose in poses:
        got, want = rays.cast(pose), plain(rays, pose)
        np.testing.assert_array_equal(got, want)
        hits += np.count_nonzero(want < sensor.max_range)
    assert hits > 0  # the beams hit walls: the comparison is not all max_range


@pytest.mark.parametrize(
    "sensor",
    [lidar(), lidar(beams=7, fov=2 * np.pi), lidar(max_range=3.0), lidar(fov=0.5, beams=101)],
)
def test_culled_scans_equal_the_plain_loop_on_the_oval(sensor):
    track = instantiate(group_option("track", "oval"))
    check_scans(track, sensor, 200, np.random.default_rng(0))


@pytest.mark.parametrize("sensor", [lidar(), lidar(beams=7, fov=2 * np.pi), lidar(max_range=5.0)])
def test_culled_scans_equal_the_plain_loop_on_spielberg(real_tracks, sensor):
    check_scans(spielberg(real_tracks), sensor, 150, np.random.default_rng(1))


def test_chunks_cover_every_segment_once_within_their_circles(real_tracks):
    track = spielberg(real_tracks)
    rays = PlanarRayCaster([track.left_wall, track.right_wall], lidar())
    n = len(rays.segments)
    np.testing.assert_array_equal(rays.bounds[[0, -1]], [0, n])
    assert np.all(np.diff(rays.bounds) > 0)
    assert len(rays.circles) < n / 10  # chunks of many segments, not one each
    for q, (a, b) in enumerate(zip(rays.bounds[:-1], rays.bounds[1:], strict=True)):
        points = np.vstack([rays.segments[a:b, :2], rays.segments[rays.end[a:b], :2]])
        cx, cy, r = rays.circles[q]
        assert np.hypot(points[:, 0] - cx, points[:, 1] - cy).max() < r


def test_angle_wrap_equals_python_modulo():
    rng = np.random.default_rng(2)
    special = [0.0, -0.0, np.pi, -np.pi, TWO_PI, -TWO_PI, 3 * np.pi, -3 * np.pi, 1e-300, 50.0]
    edges = [np.nextafter(v, w) for v in (np.pi, -np.pi, TWO_PI) for w in (-10.0, 10.0)]
    for x in [*rng.uniform(-2 * TWO_PI, 2 * TWO_PI, 20000), *special, *edges]:
        want = (x + math.pi) % TWO_PI - math.pi
        got = _wrap_pi(x)
        assert got == want and math.copysign(1.0, got) == math.copysign(1.0, want), x
