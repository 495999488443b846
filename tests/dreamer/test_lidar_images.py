"""The LiDAR rasters against hand-made scans: walls at known places land in known pixels."""

import math

import numpy as np
import pytest
import torch

from f1exp.dreamer.lidar_images import BirdsEyeGrid, PolarImage, ScanProfile
from f1exp.sensors.lidar import LidarSensor
from f1exp.sensors.observation import ObservedScan


def observed(**kw):  # the observed scan; the rasters do not read the minimum range
    return ObservedScan(min_range=0.0, **kw)


# The default sensor (conf/env/default.yaml): 1080 beams over 4.7 rad, 30 m, 108 observed beams.
DEFAULT = observed(beams=1080, fov=4.7, downsample=10, max_range=30.0, offset=0.275)
# Three observed beams at -3 pi / 8, 0, +3 pi / 8 (groups of 3 raw beams, pi / 8 apart).
THREE = observed(beams=9, fov=math.pi, downsample=3, max_range=30.0, offset=0.3)
POLAR_VALUES = dict(free=0.0, hit=1.0, occluded=0.5)
BEV_VALUES = dict(unknown=0.5, free=0.0, hit=1.0)


def bev(geometry, ray_fill=False, origin="sensor", **extent):
    grid = dict(rows=64, cols=64, x_min=-4.1, x_max=11.9, y_min=-8.1, y_max=7.9)
    grid.update(extent)
    return BirdsEyeGrid(geometry, origin=origin, ray_fill=ray_fill, **grid, **BEV_VALUES)


def pixel_centres(grid):
    """Centres (x, y) in metres of every pixel, (rows, cols) each, from the grid's extent."""
    x = grid.x_max - (np.arange(grid.rows) + 0.5) * grid.dx
    y = grid.y_max - (np.arange(grid.cols) + 0.5) * grid.dy
    return np.meshgrid(x, y, indexing="ij")


def test_observed_beam_angles_are_the_group_means_of_the_sensor_beams():
    sensor = LidarSensor(1080, 4.7, 30.0, 0.0, 0.0, 0.275)
    expected = sensor.angles().reshape(108, 10).mean(axis=1)
    np.testing.assert_allclose(DEFAULT.angles(), expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(THREE.angles(), [-3 * math.pi / 8, 0.0, 3 * math.pi / 8], atol=1e-12)
    assert DEFAULT.angle_increment() == pytest.approx(expected[1] - expected[0])


def test_geometry_from_config_names_missing_keys_and_bad_values():
    node = dict(beams=1080, fov=4.7, downsample=10, max_range=30.0, offset=0.275, noise_std=0.01,
                min_range=0.0)  # fmt: skip
    assert ObservedScan.from_lidar(node) == DEFAULT
    del node["max_range"]
    with pytest.raises(KeyError, match=r"env\.lidar.*max_range"):
        ObservedScan.from_lidar(node)
    with pytest.raises(ValueError, match="env.lidar.downsample"):
        observed(beams=1080, fov=4.7, downsample=7, max_range=30.0, offset=0.0)


def test_polar_wall_at_two_metres_fills_the_same_bin_of_every_beam():
    polar = PolarImage(DEFAULT, bins=64, **POLAR_VALUES)
    scan = torch.full((2, 108), 2.0 / 30.0)
    image = polar(scan)
    assert image.shape == (2, 1, 64, 108)
    hit_bin = math.floor(2.0 / 30.0 * 64)
    assert hit_bin == 4
    assert (image[:, 0, hit_bin] == 1.0).all()
    assert (image[:, 0, :hit_bin] == 0.0).all()
    assert (image[:, 0, hit_bin + 1 :] == 0.5).all()


def test_polar_bins_of_single_beams_and_no_return():
    geometry = observed(beams=5, fov=math.pi, downsample=1, max_range=10.0, offset=0.0)
    polar = PolarImage(geometry, bins=10, **POLAR_VALUES)
    # 1 m bins: 0.5 m -> bin 0, 3.2 m -> bin 3, 9.99 m -> bin 9, 0 m -> bin 0, 10 m: no return.
    scan = torch.tensor([[0.05, 0.32, 0.999, 0.0, 1.0]])
    image = polar(scan)[0, 0]
    for beam, hit_bin in enumerate([0, 3, 9, 0]):
        column = image[:, beam]
        assert torch.nonzero(column == 1.0).flatten().tolist() == [hit_bin]
        assert (column[:hit_bin] == 0.0).all() and (column[hit_bin + 1 :] == 0.5).all()
    assert (image[:, 4] == 0.0).all()  # no return within range: free all the way


def test_polar_image_carries_no_gradient():
    scan = torch.full((1, 108), 0.5, requires_grad=True)
    assert not PolarImage(DEFAULT, bins=16, **POLAR_VALUES)(scan).requires_grad
    assert not ScanProfile(DEFAULT)(scan).requires_grad


def test_bev_single_beam_straight_ahead_lands_in_one_pixel():
    scan = torch.ones(1, 3)  # no returns ...
    scan[0, 1] = 3.0 / 30.0  # ... except the beam at angle 0: 3 m ahead
    image = bev(THREE)(scan)[0, 0]
    assert image.shape == (64, 64)
    # (3, 0) m: row (11.9 - 3) / 0.25 = 35.6 -> 35, column (7.9 - 0) / 0.25 = 31.6 -> 31.
    assert torch.nonzero(image == 1.0).tolist() == [[35, 31]]
    assert (image != 1.0).sum() == 64 * 64 - 1 and (image[image != 1.0] == 0.5).all()
    # Centred on base_link, 0.3 m behind the sensor: x = 3.3 m -> row 34.4 -> 34.
    image = bev(THREE, origin="base_link")(scan)[0, 0]
    assert torch.nonzero(image == 1.0).tolist() == [[34, 31]]


def test_bev_wall_one_metre_to_the_left_lies_in_the_column_at_y_plus_one():
    angles = LidarSensor(1080, 4.7, 30.0, 0.0, 0.0, 0.0).angles().reshape(108, 10).mean(axis=1)
    # A straight wall along x at y = +1 m: beam j hits it at 1 / sin(theta_j) if that is in range.
    with np.errstate(divide="ignore"):
        ranges = np.where(np.sin(angles) > 1.0 / 30.0, 1.0 / np.sin(angles), 30.0)
    ranges = np.minimum(ranges, 30.0)
    scan = torch.tensor(ranges / 30.0, dtype=torch.float32)[None]
    grid = bev(DEFAULT, cols=16, y_min=-2.1, y_max=1.9)
    image = grid(scan)[0, 0]
    # y = 1 lies in column (1.9 - 1) / 0.25 = 3.6 -> 3; each hit x = cot(theta) in its row.
    hit = ranges < 30.0
    x = np.cos(angles[hit]) / np.sin(angles[hit])
    x = x[(x >= -4.1) & (x < 11.9)]
    expected = {(int(np.floor((11.9 - xi) / 0.25)), 3) for xi in x}
    assert len(expected) > 20
    assert {tuple(p) for p in torch.nonzero(image == 1.0).tolist()} == expected


def test_bev_ray_fill_marks_pixels_before_the_hit_free():
    # A full circle of beams, 1 degree apart, all hitting a round wall 2 m away.
    geometry = observed(beams=360, fov=2 * math.pi * 359 / 360, downsample=1, max_range=10.0,
                            offset=0.0)  # fmt: skip
    grid = bev(geometry, ray_fill=True, rows=40, cols=40, x_min=-5, x_max=5, y_min=-5, y_max=5)
    image = grid(torch.full((1, 360), 0.2))[0, 0].numpy()
    px, py = pixel_centres(grid)
    dist = np.hypot(px, py)
    hit = image == 1.0
    # Hits lie on the ring: their pixel centres within half a pixel diagonal of 2 m.
    assert hit.sum() > 20 and (np.abs(dist[hit] - 2.0) <= 0.125 * math.sqrt(2) + 1e-6).all()
    # Every other pixel is free exactly when its centre is nearer than the wall.
    np.testing.assert_array_equal(image[~hit] == 0.0, dist[~hit] < 2.0)
    np.testing.assert_array_equal(image[~hit] == 0.5, dist[~hit] >= 2.0)


def test_bev_ray_fill_stays_inside_the_field_of_view():
    # Three beams at -3 pi / 8, 0, 3 pi / 8, each standing for a 3 pi / 8 sector (its group of
    # three raw beams pi / 8 apart): together |angle| <= 9 pi / 16. No return within range.
    grid = bev(THREE, ray_fill=True, rows=32, cols=32, x_min=-4, x_max=4, y_min=-4, y_max=4)
    image = grid(torch.ones(1, 3))[0, 0].numpy()
    px, py = pixel_centres(grid)
    phi = np.arctan2(py, px)
    inside = np.abs(phi) <= 9 * math.pi / 16
    assert 0 < inside.sum() < inside.size
    np.testing.assert_array_equal(image == 0.0, inside)
    np.testing.assert_array_equal(image == 0.5, ~inside)


def test_bev_batches_are_independent_and_out_of_grid_hits_dropped():
    scans = torch.ones(3, 3)
    scans[0, 1] = 3.0 / 30.0
    scans[1, 1] = 20.0 / 30.0  # 20 m ahead: beyond x_max = 11.9 m
    images = bev(THREE)(scans)
    assert images.shape == (3, 1, 64, 64)
    assert (images == 1.0).flatten(1).sum(1).tolist() == [1, 0, 0]


def test_rasters_reject_scans_of_the_wrong_width():
    with pytest.raises(ValueError, match="env.lidar.downsample"):
        PolarImage(DEFAULT, bins=8, **POLAR_VALUES)(torch.zeros(2, 54))
    with pytest.raises(ValueError, match="origin"):
        bev(THREE, origin="map")
