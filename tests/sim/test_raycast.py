"""The LiDAR ray caster against closed-form ranges (noise off: RayCaster returns exact distances).

Arenas are wall polylines built here, independent of f1exp.tracks: a circle (a regular polygon of
CIRCLE_SIDES sides, whose distance from the true circle is at most R (1 - cos(pi / sides))) and
rectangles.
"""

import numpy as np
import pytest

from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.raycast import RayCaster
from f1exp.sim.scene import RayScene, WallSpec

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
