"""The contact prefilter (f1exp.sim.wall_proximity) never hides a contact: wherever MuJoCo finds
the footprint touching a wall, a wall is near; so WallScene answers the same with and without it,
and without asking MuJoCo for most poses on the road."""

import numpy as np
import pytest
from hydra.utils import instantiate

from f1exp.config import group_option
from f1exp.sim.scene import WallScene

F1TENTH = instantiate(group_option("vehicle", "f1tenth")).footprint
SPEC = instantiate(group_option("sim", "single_track").walls)
MARGIN = float(group_option("sim", "single_track").contact_margin)


def circle(radius, n):
    phi = 2 * np.pi * np.arange(n) / n
    return radius * np.stack([np.cos(phi), np.sin(phi)], 1)


def star(points=5, outer=2.5, inner=0.6):
    """An island with acute tips: clipped wall pieces (convex prisms) at each tip."""
    phi = np.pi * np.arange(2 * points) / points
    r = np.where(np.arange(2 * points) % 2 == 0, outer, inner)
    return np.stack([r * np.cos(phi), r * np.sin(phi)], 1)


def compare(walls, poses):
    plain = WallScene(walls, SPEC, F1TENTH)
    filtered = WallScene(walls, SPEC, F1TENTH, contact_margin=MARGIN)
    touching = np.array([plain.footprint_collides(p) for p in poses])
    near = np.array([filtered.proximity.near(*p) for p in poses])
    assert not np.any(touching & ~near)  # every contact is near a wall
    np.testing.assert_array_equal([filtered.footprint_collides(p) for p in poses], touching)
    assert 0.05 < touching.mean() < 0.95  # both answers occur
    return touching, near


def track_poses(track, count, rng):
    s = rng.uniform(0.0, track.length, count)
    poses = track.pose_at(s, rng.uniform(-1.6, 1.6, count))  # on the road and into the walls
    poses[:, 2] += rng.uniform(-np.pi, np.pi, count)
    return poses


def test_prefilter_agrees_with_mujoco_on_the_oval():
    track = instantiate(group_option("track", "oval"))
    touching, near = compare([track.left_wall, track.right_wall],
                             track_poses(track, 4000, np.random.default_rng(0)))  # fmt: skip
    # Near means within a millimetre of touching: almost only the touching poses.
    assert (near & ~touching).mean() < 0.01


def test_prefilter_agrees_with_mujoco_on_spielberg(real_tracks):
    cfg = group_option("track", "csv")
    cfg.path = str(real_tracks / "Spielberg_centerline.csv")
    track = instantiate(cfg)
    compare([track.left_wall, track.right_wall], track_poses(track, 4000, np.random.default_rng(1)))


def test_prefilter_agrees_with_mujoco_around_acute_tips():
    rng = np.random.default_rng(2)
    r, phi = rng.uniform(0.5, 3.5, 4000), rng.uniform(0, 2 * np.pi, 4000)
    poses = np.stack([r * np.cos(phi), r * np.sin(phi), rng.uniform(-np.pi, np.pi, 4000)], 1)
    compare([circle(6.0, 120), star()], poses)


def test_poses_grazing_a_wall_go_to_mujoco():
    """Footprints moved towards a straight wall in steps far finer than the margin: the
    prefilter turns to near before MuJoCo's answer turns to touching."""
    track = instantiate(group_option("track", "oval"), straight_length=40.0)
    walls = [track.left_wall, track.right_wall]
    plain = WallScene(walls, SPEC, F1TENTH)
    filtered = WallScene(walls, SPEC, F1TENTH, contact_margin=MARGIN)
    half_width = 0.5 * F1TENTH.width
    wall_y = track.left_wall[0, 1]  # the inner wall above the bottom straight, at y = -3.9
    touched = 0
    for gap in np.linspace(2 * MARGIN, -MARGIN, 301):
        pose = np.array([0.3, wall_y - half_width - gap, 0.0])
        touched += plain.footprint_collides(pose)
        if plain.footprint_collides(pose):
            assert filtered.proximity.near(*pose)
        assert filtered.footprint_collides(pose) == plain.footprint_collides(pose)
    assert 0 < touched < 301  # the sweep crosses the wall's face


def test_off_the_map_is_far_and_non_finite_goes_to_mujoco():
    track = instantiate(group_option("track", "oval"))
    scene = WallScene([track.left_wall, track.right_wall], SPEC, F1TENTH, contact_margin=MARGIN)
    assert not scene.proximity.near(1e4, -1e4, 0.3)
    assert scene.proximity.near(np.nan, 0.0, 0.0)


def test_margin_must_be_positive():
    track = instantiate(group_option("track", "oval"))
    with pytest.raises(ValueError, match="contact_margin"):
        WallScene([track.left_wall, track.right_wall], SPEC, F1TENTH, contact_margin=0.0)
