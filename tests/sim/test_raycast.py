"""The LiDAR ray caster against closed-form ranges (noise off: RayCaster returns exact distances).

Arenas are wall polylines built here, independent of f1exp.tracks: a circle (a regular polygon of
CIRCLE_SIDES sides, whose distance from the true circle is at most R (1 - cos(pi / sides))) and
rectangles. The sweeps through wall vertices use the oval's and a real circuit's walls, with the
exact 2-D intersection of each beam with the wall polylines as truth.
"""

import mujoco
import numpy as np
import pytest
from hydra.utils import instantiate

from f1exp.config import group_option
from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.planar_rays import PlanarRayCaster
from f1exp.sim.raycast import RayCaster
from f1exp.sim.scene import RayScene, WallSpec, ray_geomgroup
from f1exp.sim.wall_pieces import away_from_road
from f1exp.tracks.geometry import point_in_polygon

CIRCLE_SIDES = 2000
RADIUS = 5.0
OFFSET = 0.275  # m, sensor ahead of base_link (f1tenth_gym_ros)
HEIGHT = 0.1  # m
# Mesh vertices are float32 in MuJoCo: about 1e-7 m of a few-metre strip, more at grazing angles.
TOL = 1e-4


def spec(ray_geoms="mesh", segments=10):
    return WallSpec(
        height=0.3, thickness=0.05, ray_geoms=ray_geoms, segments_per_mesh=segments, friction=0.5
    )


def lidar(beams=1080, fov=4.7, max_range=30.0):
    return LidarSensor(beams, fov, max_range, min_range=0.0, noise_std=0.0, offset=OFFSET)


def circle(radius=RADIUS, sides=CIRCLE_SIDES):
    t = np.arange(sides) * 2 * np.pi / sides
    return radius * np.stack([np.cos(t), np.sin(t)], axis=1)


def rectangle(x0, y0, x1, y1):
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


def caster(walls, sensor, near_range=None, **kw):
    scene = RayScene(walls, spec(**kw))
    return RayCaster(scene.model, scene.data, sensor, HEIGHT, near_range)


def circle_ranges(pose, sensor, radius):
    """Distance from the offset sensor point along each beam to the circle |p| = radius."""
    x, y, yaw = pose
    p = np.array([x, y]) + OFFSET * np.array([np.cos(yaw), np.sin(yaw)])
    a = yaw + sensor.angles()
    d = np.stack([np.cos(a), np.sin(a)], axis=1)
    b = d @ p
    return -b + np.sqrt(b**2 - (p @ p - radius**2))


@pytest.mark.parametrize("ray_geoms", ["mesh", "box"])
@pytest.mark.parametrize("pose", [(0.0, 0.0, 0.0), (-OFFSET, 0.0, 0.0), (1.2, -0.7, 2.0)])
def test_circular_arena_matches_circle_geometry(ray_geoms, pose):
    sensor = lidar()
    got = caster([circle()], sensor, ray_geoms=ray_geoms).cast(np.array(pose))
    sagitta = RADIUS * (1 - np.cos(np.pi / CIRCLE_SIDES))
    want = circle_ranges(pose, sensor, RADIUS)
    # The polygon lies inside the circle: ranges short by at most the sagitta (over the cosine
    # of the incidence, which stays near 1 inside a circle), never long.
    assert np.all(got <= want + TOL)
    assert np.all(got >= want - 2 * sagitta - TOL)
    if pose[:2] == (-OFFSET, 0.0):  # sensor at the centre: every beam reads the radius
        np.testing.assert_allclose(got, RADIUS, atol=2 * sagitta + TOL)


def test_facing_a_straight_wall_reads_d_over_cos():
    sensor = lidar()
    d = 2.0  # m from the sensor to the wall ahead
    # Room: the front wall at x = d (sensor at the origin), the others far beyond max range.
    room = rectangle(-40.0, -40.0, d, 40.0)
    got = caster([room], sensor).cast(np.array([-OFFSET, 0.0, 0.0]))
    angles = sensor.angles()
    front = np.abs(angles) < np.arctan(40.0 / d) - 0.01  # beams whose first hit is that wall
    assert front.sum() > 500
    want = np.minimum(d / np.cos(angles[front]), sensor.max_range)
    np.testing.assert_allclose(got[front], want, atol=TOL)
    assert np.all(got[~front] == sensor.max_range)  # the side walls are 40 m away


def test_beam_zero_points_right_and_a_left_wall_shows_in_high_beams():
    sensor = lidar(max_range=3.0)
    gap = 1.0  # m from the sensor to the only wall within range, on the car's left
    room = rectangle(-50.0, -50.0, 50.0, gap)
    got = caster([room], sensor).cast(np.array([-OFFSET, 0.0, 0.0]))
    angles = sensor.angles()
    sees = np.sin(angles) * sensor.max_range > gap  # beams that reach y = gap within range
    assert angles[0] == pytest.approx(-sensor.fov / 2)
    assert np.flatnonzero(sees).min() > sensor.beams // 2  # only high-index beams see it
    np.testing.assert_allclose(got[sees], gap / np.sin(angles[sees]), atol=TOL)
    assert np.all(got[~sees] == sensor.max_range)


def test_two_pass_cast_equals_one_pass():
    sensor = lidar()
    walls = [circle(6.0, 400), circle(3.0, 300)]  # a ring road
    one, two = caster(walls, sensor), caster(walls, sensor, near_range=2.0)
    rng = np.random.default_rng(0)
    for _ in range(5):
        r, phi, yaw = rng.uniform(3.6, 5.4), rng.uniform(0, 2 * np.pi), rng.uniform(-np.pi, np.pi)
        pose = np.array([r * np.cos(phi), r * np.sin(phi), yaw])
        a, b = one.cast(pose), two.cast(pose)
        assert np.any(a > 2.0) and np.any(a < 2.0)  # both passes had work
        np.testing.assert_array_equal(a, b)


def test_mesh_and_box_walls_agree():
    sensor = lidar()
    walls = [circle(6.0, 400), circle(3.0, 300)]
    pose = np.array([4.5, 0.0, 1.0])
    a = caster(walls, sensor, ray_geoms="mesh", segments=7).cast(pose)
    b = caster(walls, sensor, ray_geoms="box").cast(pose)
    np.testing.assert_allclose(a, b, atol=TOL)


def test_ranges_capped_at_max_range_when_nothing_is_hit():
    sensor = lidar(max_range=4.0)
    got = caster([circle(30.0, 500)], sensor).cast(np.array([0.0, 0.0, 0.3]))
    assert np.all(got == 4.0)


def test_bad_heights_are_refused():
    scene = RayScene([circle()], spec())
    with pytest.raises(ValueError, match="lidar_height"):
        RayCaster(scene.model, scene.data, lidar(), 0.0, None)
    with pytest.raises(ValueError, match="lidar_near_range"):
        RayCaster(scene.model, scene.data, lidar(), HEIGHT, -1.0)


# Beams through and beside wall vertices. MuJoCo stores mesh vertices in float32 but culls rays
# with boxes built from the double ones, and neighbouring strips meet only to float32 precision
# (f1exp.sim.scene): before the fix such beams read past the wall. Truth is the exact 2-D
# intersection with the wall polylines (walls are vertical, beams horizontal).
VERTEX_SHIFTS = (0.0, 1e-9, 1e-7, 1e-5)  # m along the wall from a vertex where a beam aims
AIM_DISTANCE = 0.5  # m from the beam's origin to the vertex
AIM_TILTS = (0.0, 0.6, -0.6)  # rad: origins on the vertex normal and turned about the vertex
# m: origins at least this far in front of both segments at the vertex, so that no beam grazes
# a corner (there a float32 rounding of the vertex decides whether the beam touches it)
FRONT_MARGIN = 0.1
SWEEP_TOL = 1e-3  # m
# Truth lengthens each segment by this fraction at both ends: a ray exactly through a shared
# vertex then meets one of the two (in floating point it may miss both by round-off, ~1e-16).
# Only beams grazing a corner could tell, and FRONT_MARGIN keeps those out.
SEGMENT_OVERHANG = 1e-9


def exact_ranges(origins, directions, walls, max_range):
    """Distance from each origin (R, 2) along its unit direction (R, 2) to the nearest wall."""
    a = np.vstack(walls)
    e = np.vstack([np.roll(w, -1, axis=0) - w for w in walls])
    lo_xy, hi_xy = np.minimum(a, a + e), np.maximum(a, a + e)
    order = np.argsort(origins[:, 0])  # blocks of nearby origins (in x) share few segments
    out = np.full(len(origins), max_range)
    for block in np.array_split(order, max(1, len(order) // 256)):
        o, u = origins[block, None], directions[block, None]
        # only segments whose bounding box comes within max_range of the block can be hit
        near = np.all(lo_xy < o[:, 0].max(axis=0) + max_range, axis=1)
        near &= np.all(hi_xy > o[:, 0].min(axis=0) - max_range, axis=1)
        rel, en = a[near] - o, e[near]  # segment starts seen from each origin
        den = u[..., 0] * en[:, 1] - u[..., 1] * en[:, 0]  # o + t u = a + w e
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (rel[..., 0] * en[:, 1] - rel[..., 1] * en[:, 0]) / den
            w = (rel[..., 0] * u[..., 1] - rel[..., 1] * u[..., 0]) / den
        hit = (t > 0) & (w >= -SEGMENT_OVERHANG) & (w <= 1 + SEGMENT_OVERHANG)
        out[block] = np.minimum(np.where(hit, t, np.inf).min(axis=1, initial=np.inf), max_range)
    return out


def vertex_beams(walls):
    """Beams aimed at and beside every vertex, from the road: origins (N, 2) and unit
    directions (N, 2 len(VERTEX_SHIFTS), 2), for the aim points on the segment after the vertex
    and on the one before it."""
    normals = away_from_road(walls)
    outer, inner = walls if point_in_polygon(walls[1][0], walls[0]) else walls[::-1]
    origins, directions = [], []
    for p, n in zip(walls, normals, strict=True):
        vn = n + np.roll(n, 1, axis=0)  # vertex normals, away from the road
        vn /= np.hypot(vn[:, 0], vn[:, 1])[:, None]
        ahead = np.roll(p, -1, axis=0) - p  # segment k, from vertex k
        ahead /= np.hypot(ahead[:, 0], ahead[:, 1])[:, None]
        behind = np.roll(ahead, 1, axis=0)  # segment k - 1, into vertex k
        aims = np.stack([p + f * along for f in VERTEX_SHIFTS for along in (ahead, -behind)], 1)
        for tilt in AIM_TILTS:
            c, s = np.cos(tilt), np.sin(tilt)
            towards = np.stack([c * vn[:, 0] - s * vn[:, 1], s * vn[:, 0] + c * vn[:, 1]], 1)
            o = p - AIM_DISTANCE * towards
            front = np.minimum(
                np.sum((p - o) * n, axis=1), np.sum((p - o) * np.roll(n, 1, axis=0), axis=1)
            )
            keep = (front > FRONT_MARGIN) & point_in_polygon(o, outer)
            keep &= ~point_in_polygon(o, inner)
            d = aims[keep] - o[keep, None]
            origins.append(o[keep])
            directions.append(d / np.linalg.norm(d, axis=2, keepdims=True))
    return np.vstack(origins), np.vstack(directions)


def cast_towards(scene, origins, directions, max_range):
    """mj_multiRay from each origin (at HEIGHT) along its directions; no hit reads max_range."""
    count = directions.shape[1]
    vec = np.zeros((count, 3))
    dist, geomid = np.zeros(count), np.zeros(count, np.int32)
    out = np.empty(directions.shape[:2])
    for i, o in enumerate(origins):
        vec[:, :2] = directions[i]
        point = np.array([o[0], o[1], HEIGHT])
        mujoco.mj_multiRay(
            scene.model, scene.data, point, vec.reshape(-1), ray_geomgroup(), 1, -1, geomid,
            dist, None, count, max_range,
        )  # fmt: skip
        out[i] = np.where(dist < 0, max_range, np.minimum(dist, max_range))
    return out


def check_vertex_sweep(walls, segments):
    scene = RayScene(walls, spec(segments=segments))
    origins, directions = vertex_beams(walls)
    max_range = 2 * AIM_DISTANCE
    count = directions.shape[1]
    want = exact_ranges(np.repeat(origins, count, 0), directions.reshape(-1, 2), walls, max_range)
    want = want.reshape(-1, count)
    assert np.all(want < AIM_DISTANCE + FRONT_MARGIN)  # every beam meets a wall near its aim
    got = cast_towards(scene, origins, directions, max_range)
    i, j = np.unravel_index(np.argmax(np.abs(got - want)), got.shape)
    assert abs(got[i, j] - want[i, j]) <= SWEEP_TOL, (
        f"beam from {origins[i]} along {directions[i, j]}: {got[i, j]} m, exact {want[i, j]} m"
    )


@pytest.mark.parametrize("segments", [1, 10, 100_000])  # every vertex a seam; default; one strip
def test_beams_through_and_beside_vertices_on_the_oval(segments):
    track = instantiate(group_option("track", "oval"), straight_length=40.0)
    check_vertex_sweep([track.left_wall, track.right_wall], segments)


def test_beams_through_and_beside_vertices_on_a_real_circuit(real_tracks):
    cfg = group_option("track", "csv")
    cfg.path = str(real_tracks / "Spielberg_centerline.csv")
    track = instantiate(cfg)
    check_vertex_sweep([track.left_wall, track.right_wall], 10)


def planar_towards(walls, origins, directions, max_range):
    """The planar caster from each origin along its directions: one single-beam LiDAR per
    direction (offset 0), its pose turned to face the aim."""
    one_beam = LidarSensor(2, 1e-3, max_range, min_range=0.0, noise_std=0.0, offset=0.0)
    rays = PlanarRayCaster(walls, one_beam)
    half = 0.5 * one_beam.fov  # beam 0 points at -fov/2 from the heading
    yaw = np.arctan2(directions[..., 1], directions[..., 0]) + half
    return np.array(
        [[rays.cast((*o, a))[0] for a in yaws] for o, yaws in zip(origins, yaw, strict=True)]
    )


@pytest.mark.parametrize(("track_name", "stride"), [("oval", 1), ("spielberg", 5)])
def test_planar_beams_through_and_beside_every_vertex(track_name, stride, request):
    """Every vertex of the 40 m oval (and every 5th origin of Spielberg's, to stay fast)."""
    if track_name == "oval":
        cfg = group_option("track", "oval")
        track = instantiate(cfg, straight_length=40.0)
    else:
        cfg = group_option("track", "csv")
        cfg.path = str(request.getfixturevalue("real_tracks") / "Spielberg_centerline.csv")
        track = instantiate(cfg)
    walls = [track.left_wall, track.right_wall]
    origins, directions = vertex_beams(walls)
    origins, directions = origins[::stride], directions[::stride]
    max_range = 2 * AIM_DISTANCE
    count = directions.shape[1]
    want = exact_ranges(np.repeat(origins, count, 0), directions.reshape(-1, 2), walls, max_range)
    got = planar_towards(walls, origins, directions, max_range).reshape(-1)
    worst = np.argmax(np.abs(got - want))
    # exact in double precision: the casters solve the same 2-D intersection
    assert abs(got[worst] - want[worst]) <= 1e-9, (
        f"beam {worst}: {got[worst]} m, exact {want[worst]} m"
    )


def test_beam_through_the_first_vertex_of_the_oval():
    # The reported case: the sensor right below the inner wall's first vertex (x = 0, y = -3.9 on
    # a 2.2 m wide road around y = -5), the middle of 3 beams over pi straight at it.
    track = instantiate(group_option("track", "oval"), straight_length=40.0)
    walls = [track.left_wall, track.right_wall]
    np.testing.assert_array_equal(track.left_wall[0], [0.0, -3.9])
    sensor = lidar(beams=3, fov=np.pi)
    pose = np.array([0.0, -5.0, np.pi / 2])
    got = caster(walls, sensor, near_range=5.0).cast(pose)
    assert got[1] == pytest.approx(-3.9 - (-5.0 + OFFSET), abs=TOL)
    np.testing.assert_allclose(got, PlanarRayCaster(walls, sensor).cast(pose), atol=TOL)


def test_planar_caster_refuses_a_non_finite_pose():
    track = instantiate(group_option("track", "oval"))
    rays = PlanarRayCaster([track.left_wall, track.right_wall], lidar(beams=3, fov=np.pi))
    with pytest.raises(ValueError, match="finite"):
        rays.cast(np.array([0.0, np.nan, 0.0]))
