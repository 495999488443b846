"""Headless rendering: pixels where the geometry says they must be."""

import matplotlib.image as mpimg
import numpy as np
import pytest
from hydra.utils import instantiate

from f1exp.config import group_option
from f1exp.sensors.lidar import LidarSensor
from f1exp.sim import render
from f1exp.sim.render import render_topdown, save_trajectory_png

W, H, MARGIN = 640, 480, 10
F1TENTH = instantiate(group_option("vehicle", "f1tenth")).footprint


@pytest.fixture(scope="module")
def oval():
    return instantiate(group_option("track", "oval"))


def pixel(track, xy):
    """Where a world point lands, computed from the bounds (the view's contract)."""
    xmin, ymin, xmax, ymax = track.bounds()
    scale = min((W - 2 * MARGIN) / (xmax - xmin), (H - 2 * MARGIN) / (ymax - ymin))
    x0 = xmin - (W / scale - (xmax - xmin)) / 2
    y0 = ymin - (H / scale - (ymax - ymin)) / 2
    col, row = (xy[0] - x0) * scale, H - (xy[1] - y0) * scale
    return int(row), int(col)


def test_road_off_road_and_car_pixels(oval):
    img = render_topdown(
        oval, oval.pose_at(10.0), width=W, height=H, margin_px=MARGIN, footprint=F1TENTH
    )
    assert img.shape == (H, W, 3) and img.dtype == np.uint8
    on_road = oval.pose_at(30.0)[:2]  # the centerline, far from the car
    assert tuple(img[pixel(oval, on_road)]) == render.ROAD
    assert tuple(img[pixel(oval, (0.0, 0.0))]) == render.OFF_ROAD  # the oval's infield
    car_centre = oval.pose_at(10.0 + F1TENTH.center_offset)[:2]
    assert tuple(img[pixel(oval, car_centre)]) == render.CAR


def test_lidar_hits_are_drawn_on_the_walls(oval):
    lidar = LidarSensor(36, 4.7, 30.0, 0.0, 0.0, 0.275)
    pose = oval.pose_at(5.0)
    ranges = np.full(36, 1.0)  # pretend every beam hit something 1 m away
    img = render_topdown(
        oval, pose, ranges, lidar, width=W, height=H, margin_px=MARGIN, footprint=F1TENTH
    )
    origin = pose[:2] + 0.275 * np.array([np.cos(pose[2]), np.sin(pose[2])])
    a = pose[2] + lidar.angles()
    hits = origin + np.stack([np.cos(a), np.sin(a)], axis=1)
    colours = {tuple(img[pixel(oval, h)]) for h in hits[2:-2]}  # clear of the car's own body
    assert colours <= {render.HIT, render.CAR}
    assert render.HIT in colours
    with pytest.raises(ValueError, match="lidar"):
        render_topdown(oval, pose, ranges, footprint=F1TENTH)


def test_trajectory_coloured_by_speed(oval):
    s = np.linspace(20.0, 40.0, 200)
    xy = np.array([oval.pose_at(v)[:2] for v in s])
    speeds = np.linspace(0.0, 5.0, 200)
    img = render_topdown(
        oval, None, trajectory=np.c_[xy, speeds], width=W, height=H, margin_px=MARGIN
    )
    slow, fast = tuple(img[pixel(oval, xy[1])]), tuple(img[pixel(oval, xy[-2])])
    assert slow == tuple(render.SPEED_RAMP[0].astype(np.uint8))
    assert fast == tuple(render.SPEED_RAMP[-1].astype(np.uint8))


def test_save_trajectory_png(oval, tmp_path):
    xy = np.array([oval.pose_at(v)[:2] for v in np.linspace(0, oval.length, 300)])
    out = save_trajectory_png(oval, xy, np.linspace(1, 4, 299), tmp_path / "a" / "t.png", "lap")
    img = mpimg.imread(out)
    assert img.ndim == 3 and img.shape[0] > 200 and img.shape[1] > 400
    assert img[..., :3].std() > 0.05  # a picture, not a blank page
