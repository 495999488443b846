"""Car-car geometry against hand-computed cases: rectangle contact, fault, LiDAR on a box."""

import math

import numpy as np

from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.cars import (
    car_contacts,
    drives_into,
    footprint_corners,
    lower_to_rectangles,
    rectangles_touch,
)
from f1exp.sim.scene import Footprint

# The F1TENTH body (conf/vehicle/f1tenth.yaml): 0.58 x 0.31 m, centre 0.1651 m ahead of base_link.
BODY = Footprint(length=0.58, width=0.31, center_offset=0.1651)
HL, HW = 0.29, 0.155  # half length, half width
FAULT = 0.05  # m/s: conf/race/default.yaml fault_speed
# Beam 4 of 9 over pi points straight ahead.
LIDAR = LidarSensor(beams=9, fov=math.pi, max_range=30.0, min_range=0.0, noise_std=0.0,
                    offset=0.275)  # fmt: skip


def centred(x, y, yaw):
    """The base_link pose whose footprint centre is at (x, y)."""
    return np.array(
        [x - BODY.center_offset * math.cos(yaw), y - BODY.center_offset * math.sin(yaw), yaw]
    )


def corners(x, y, yaw):
    return footprint_corners(BODY, centred(x, y, yaw)[None])[0]


def test_footprint_corners_sit_about_the_body_centre():
    got = footprint_corners(BODY, np.array([[1.0, 2.0, 0.0]]))[0]
    cx = 1.0 + 0.1651
    want = [[cx - HL, 2 - HW], [cx + HL, 2 - HW], [cx + HL, 2 + HW], [cx - HL, 2 + HW]]
    np.testing.assert_allclose(got, want, atol=1e-12)


def test_nose_to_tail_rectangles_touch_at_one_length_and_part_beyond():
    a = corners(0.0, 0.0, 0.0)
    assert rectangles_touch(a, corners(0.58, 0.0, 0.0))  # faces meet at x = 0.29
    assert rectangles_touch(a, corners(0.3, 0.1, 0.0))  # overlapping
    assert not rectangles_touch(a, corners(0.5801, 0.0, 0.0))
    assert not rectangles_touch(a, corners(0.0, 0.3101, 0.0))  # side by side, 0.1 mm apart
    assert rectangles_touch(a, corners(0.0, 0.31, 0.0))


def test_a_broadside_rectangle_touches_at_half_length_plus_half_width():
    a = corners(0.0, 0.0, 0.0)
    assert rectangles_touch(a, corners(HL + HW, 0.0, math.pi / 2))  # 0.445 m
    assert not rectangles_touch(a, corners(HL + HW + 1e-4, 0.0, math.pi / 2))


def test_a_corner_into_a_face_is_found_by_the_rotated_axes():
    # B turned 45 degrees: its corner reaches HL*cos45 + HW*sin45 = 0.3147 m from its centre
    # towards -x; A's front face is at +0.29.
    reach = (HL + HW) / math.sqrt(2.0)
    a = corners(0.0, 0.0, 0.0)
    assert rectangles_touch(a, corners(HL + reach - 1e-4, 0.0, math.pi / 4))
    assert not rectangles_touch(a, corners(HL + reach + 1e-4, 0.0, math.pi / 4))


def test_fault_is_the_car_whose_velocity_points_into_the_other():
    assert drives_into(np.zeros(2), np.array([2.0, 0.0]), np.array([1.0, 0.0]), FAULT)
    assert not drives_into(np.array([1.0, 0.0]), np.array([1.0, 0.0]), np.zeros(2), FAULT)
    # creeping towards it slower than the fault speed is standing still
    assert not drives_into(np.zeros(2), np.array([0.04, 0.0]), np.array([1.0, 0.0]), FAULT)
    poses = np.array([centred(0.0, 0.0, 0.0), centred(0.5, 0.0, 0.0)])  # overlapping
    rear, front = car_contacts(BODY, poses, [3.0, 1.0], FAULT)
    assert [(c.cause, c.other, c.at_fault) for c in rear] == [("car", 1, True)]
    assert [(c.cause, c.other, c.at_fault) for c in front] == [("car", 0, False)]
    head_on = np.array([centred(0.0, 0.0, 0.0), centred(0.5, 0.0, math.pi)])
    assert all(c[0].at_fault for c in car_contacts(BODY, head_on, [1.0, 1.0], FAULT))
    assert not any(c[0].at_fault for c in car_contacts(BODY, poses, [0.0, 0.0], FAULT))
    apart = np.array([centred(0.0, 0.0, 0.0), centred(0.6, 0.0, 0.0)])
    assert car_contacts(BODY, apart, [3.0, 0.0], FAULT) == [[], []]


def test_the_front_beam_reads_the_near_face_of_a_car_ahead():
    sensor = LIDAR.offset  # base_link at the origin, heading +x
    for distance in (1.0, 4.5):
        broadside = corners(sensor + distance, 0.0, math.pi / 2)
        end_on = corners(sensor + distance, 0.0, 0.0)
        for box, half in ((broadside, HW), (end_on, HL)):
            ranges = np.full(LIDAR.beams, LIDAR.max_range)
            lower_to_rectangles(ranges, LIDAR, (0.0, 0.0, 0.0), box[None])
            assert abs(ranges[4] - (distance - half)) < 1e-12
            # Beams 45 degrees off the heading pass beside it (it spans +-atan(0.29/0.71)).
            assert ranges[3] == ranges[5] == LIDAR.max_range


def test_a_beam_keeps_a_nearer_wall_hit_and_misses_a_car_behind_the_sensor():
    ranges = np.full(LIDAR.beams, 0.5)
    lower_to_rectangles(ranges, LIDAR, (0.0, 0.0, 0.0), corners(LIDAR.offset + 2.0, 0, 0)[None])
    assert (ranges == 0.5).all()
    ranges = np.full(LIDAR.beams, LIDAR.max_range)
    lower_to_rectangles(ranges, LIDAR, (0.0, 0.0, 0.0), corners(-3.0, 0.0, 0.0)[None])
    assert (ranges == LIDAR.max_range).all()  # the 180-degree scan sees nothing behind


def every_beam_every_edge(ranges, lidar, pose, boxes):
    """The plain reference: each beam against each edge of each box, nearest hit kept."""
    x, y, yaw = pose
    p = np.array([x + lidar.offset * math.cos(yaw), y + lidar.offset * math.sin(yaw)])
    d = np.column_stack([np.cos(lidar.angles() + yaw), np.sin(lidar.angles() + yaw)])
    out = ranges.copy()
    for box in boxes:
        for k in range(4):
            a, e = box[k] - p, box[(k + 1) % 4] - box[k]
            den = d[:, 0] * e[1] - d[:, 1] * e[0]
            with np.errstate(divide="ignore", invalid="ignore"):
                t = (a[0] * e[1] - a[1] * e[0]) / den
                w = (a[0] * d[:, 1] - a[1] * d[:, 0]) / den
            hit = (den != 0) & (t > 0) & (w >= 0) & (w <= 1)
            out[hit] = np.minimum(out[hit], t[hit])
    return out


def test_the_beam_window_misses_no_hit_of_the_full_loop():
    # 1080 beams over 4.7 rad (conf/env/default.yaml); boxes anywhere around the sensor, some
    # straddling it (the sensor inside a box's circle: every beam is tried) or behind it.
    lidar = LidarSensor(beams=1080, fov=4.7, max_range=30.0, min_range=0.06, noise_std=0.0,
                        offset=0.275)  # fmt: skip
    rng = np.random.default_rng(7)
    for trial in range(200):
        pose = rng.uniform([-1, -1, -math.pi], [1, 1, math.pi])
        poses = np.column_stack([rng.uniform(-4, 4, (3, 2)), rng.uniform(-math.pi, math.pi, 3)])
        if trial % 4 == 0:
            poses[0, :2] = pose[:2] + rng.uniform(-0.4, 0.4, 2)
        boxes = footprint_corners(BODY, poses)
        walls = lidar.max_range * rng.uniform(0.1, 1.0, lidar.beams)
        got = lower_to_rectangles(walls.copy(), lidar, pose, boxes)
        np.testing.assert_allclose(got, every_beam_every_edge(walls, lidar, pose, boxes), atol=1e-9)
        # `skip` leaves one box out, as a car's scan leaves its own body
        got = lower_to_rectangles(walls.copy(), lidar, pose, boxes, skip=1)
        want = every_beam_every_edge(walls, lidar, pose, boxes[[0, 2]])
        np.testing.assert_allclose(got, want, atol=1e-9)
        # corners given clockwise: the same hits (the edges that face the sensor are found
        # from the order, whichever it is)
        got = lower_to_rectangles(walls.copy(), lidar, pose, boxes[:, ::-1], skip=1)
        np.testing.assert_allclose(got, want, atol=1e-9)


def test_a_fleets_scans_in_one_call_equal_each_cars_scan_and_lowering():
    # PlanarRayCaster.cast_many (the single-track fleet's scans): walls, then every other car's
    # box, bit for bit the one-car cast followed by the plain every-edge lowering.
    from hydra.utils import instantiate

    from f1exp.config import group_option
    from f1exp.sim.planar_rays import PlanarRayCaster

    track = instantiate(group_option("track", "oval"))
    lidar = LidarSensor(beams=1080, fov=4.7, max_range=30.0, min_range=0.06, noise_std=0.0,
                        offset=0.275)  # fmt: skip
    rays = PlanarRayCaster([track.left_wall, track.right_wall], lidar)
    rng = np.random.default_rng(3)
    hits = 0
    for _ in range(20):
        s = rng.uniform(0.0, track.length)
        # three cars within a few metres of each other: the others' bodies are in every scan
        poses = track.pose_at(s + rng.uniform(0.0, 3.0, 3), rng.uniform(-0.5, 0.5, 3))
        boxes = footprint_corners(BODY, poses)
        got = rays.cast_many(poses, boxes)
        for i, pose in enumerate(poses):
            walls = rays.cast(pose)
            others = boxes[[k for k in range(3) if k != i]]
            want = every_beam_every_edge(walls, lidar, pose, others)
            np.testing.assert_allclose(got[i], want, atol=1e-9)
            hits += np.count_nonzero(want < walls)
        # the boxes made in the call from the body's numbers: the same scans, bit for bit
        body = (0.5 * BODY.length, 0.5 * BODY.width, BODY.center_offset)
        assert np.array_equal(rays.cast_many(poses, body=body), got)
    assert hits > 0  # the other cars were seen
    with np.testing.assert_raises_regex(ValueError, "LiDAR poses must be finite"):
        rays.cast_many(np.array([[0.0, np.nan, 0.0]]), boxes[:1])
    with np.testing.assert_raises_regex(ValueError, "boxes or their body"):
        rays.cast_many(poses)
