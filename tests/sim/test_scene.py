"""Wall pieces and the footprint check, against polygon geometry computed here.

Truth for the footprint check: with base_link on the road, the footprint touches a wall exactly
when one of its corners is off the road or one of its edges crosses a wall polyline (the
footprint cannot reach past the wall band's thickness from there).
"""

import numpy as np
import pytest
from hydra.utils import instantiate

from f1exp.config import group_option
from f1exp.sim.scene import Footprint, RayScene, WallScene, WallSpec
from f1exp.sim.wall_pieces import away_from_road, validate_walls, wall_pieces
from f1exp.tracks.geometry import nearest_on_segments, point_in_polygon, polylines_cross, segments

THICKNESS = 0.05
F1TENTH = Footprint(length=0.58, width=0.31, center_offset=0.1651)


def spec():
    return WallSpec(
        height=0.3, thickness=THICKNESS, ray_geoms="mesh", segments_per_mesh=10, friction=0.5
    )


def circle(radius, sides, clockwise=False):
    t = np.arange(sides) * 2 * np.pi / sides
    pts = radius * np.stack([np.cos(t), np.sin(t)], axis=1)
    return pts[::-1] if clockwise else pts


def star(points=5, r_in=1.0, r_out=2.5):
    """An island with acute tips (36 degrees at r_out / r_in = 2.5 for 5 points)."""
    t = np.arange(2 * points) * np.pi / points
    r = np.where(np.arange(2 * points) % 2 == 0, r_out, r_in)
    return np.stack([r * np.cos(t), r * np.sin(t)], axis=1)


def piece_points(p, n):
    pieces = wall_pieces(p, n, THICKNESS, "wall")
    c, s = np.cos(pieces.box_yaw), np.sin(pieces.box_yaw)
    along, across = np.stack([c, s], 1), np.stack([-s, c], 1)
    corners = [
        pieces.box_center
        + sa * pieces.box_half_length[:, None] * along
        + sb * 0.5 * THICKNESS * across
        for sa in (-1, 1)
        for sb in (-1, 1)
    ]
    return np.vstack(corners + pieces.polygons), pieces


@pytest.mark.parametrize("clockwise", [False, True])
def test_normals_point_away_from_a_ring_road(clockwise):
    outer, inner = circle(6.0, 90, clockwise), circle(3.0, 60, clockwise)
    n_out, n_in = away_from_road([outer, inner])
    mid_out = 0.5 * (outer + np.roll(outer, -1, 0))
    mid_in = 0.5 * (inner + np.roll(inner, -1, 0))
    assert np.all(np.sum(n_out * mid_out, axis=1) > 0)  # away from the centre
    assert np.all(np.sum(n_in * mid_in, axis=1) < 0)  # into the island


def test_pieces_never_reach_into_the_road_at_acute_tips():
    island, outer = star(), circle(6.0, 120)
    n = away_from_road([outer, island])[1]
    points, pieces = piece_points(island, n)
    assert len(pieces.polygons) > 0  # the tips were clipped: the test exercises clipping
    on_wall = np.abs(nearest_on_segments(points, *segments(island))[2]) < 1e-9
    assert np.all(point_in_polygon(points, island) | on_wall)
    # The clipped pieces still back every segment: its midpoint, nudged behind, is in a piece.
    for k, poly in zip(pieces.poly_index, pieces.polygons, strict=True):
        mid = 0.5 * (island[k] + island[(k + 1) % len(island)]) + 1e-6 * n[k]
        assert point_in_polygon(mid, poly)


def test_unclipped_boxes_would_poke_into_the_road_at_those_tips():
    # Independent check that the star needs clipping: the plain box behind a tip's edge has a
    # corner on the road side.
    island = star()
    n = away_from_road([circle(6.0, 120), island])[1]
    a, b = island[0], island[1]
    corners = np.array([a + THICKNESS * n[0], b + THICKNESS * n[0]])
    assert not np.all(point_in_polygon(corners, island))


def footprint_truth(corners, outer, inner):
    on_road = point_in_polygon(corners, outer) & ~point_in_polygon(corners, inner)
    crossing = len(polylines_cross(corners, outer)) + len(polylines_cross(corners, inner))
    return not on_road.all() or crossing > 0


def check_footprints(outer, inner, sample_pose, count=600):
    scene = WallScene([outer, inner], spec(), F1TENTH)
    rng = np.random.default_rng(1)
    results = []
    while len(results) < count:
        pose = sample_pose(rng)
        if not (point_in_polygon(pose[:2], outer) and not point_in_polygon(pose[:2], inner)):
            continue  # base_link off the road: outside the truth's premise
        results.append(
            (scene.footprint_collides(pose), footprint_truth(F1TENTH.corners(pose), outer, inner))
        )
    got, want = np.array(results).T
    assert 0.1 < want.mean() < 0.9  # both answers occur
    np.testing.assert_array_equal(got, want)


def test_footprint_check_around_acute_tips():
    outer, island = circle(6.0, 120), star()

    def pose(rng):
        r, phi = rng.uniform(0.8, 3.2), rng.uniform(0, 2 * np.pi)
        return np.array([r * np.cos(phi), r * np.sin(phi), rng.uniform(-np.pi, np.pi)])

    check_footprints(outer, island, pose)


def track_footprints(track):
    walls = [track.left_wall, track.right_wall]
    outer, inner = walls if point_in_polygon(walls[1][0], walls[0]) else walls[::-1]

    def pose(rng):
        p = track.pose_at(rng.uniform(0, track.length), rng.uniform(-1.1, 1.1))
        return p + [0.0, 0.0, rng.uniform(-1.0, 1.0)]

    check_footprints(outer, inner, pose)


def test_footprint_check_on_the_oval():
    track_footprints(instantiate(group_option("track", "oval")))


def test_footprint_check_on_spielberg(real_tracks):
    cfg = group_option("track", "csv")
    cfg.path = str(real_tracks / "Spielberg_centerline.csv")
    track_footprints(instantiate(cfg))


@pytest.mark.parametrize(
    "walls, message",
    [
        ([np.zeros((2, 2))], r"walls\[0\] must be an \(M >= 3, 2\)"),
        ([circle(3, 10), np.array([[0, 0], [1, 0], [1, 0], [0, 1.0]])], r"walls\[1\] repeats"),
        ([np.array([[0, 0], [1, np.nan], [0, 1.0]])], r"walls\[0\] has non-finite"),
        ([], "at least one wall"),
    ],
)
def test_bad_walls_are_named(walls, message):
    with pytest.raises(ValueError, match=message):
        validate_walls(walls)


@pytest.mark.parametrize(
    "field, value", [("height", 0.0), ("ray_geoms", "hfield"), ("segments_per_mesh", 0)]
)
def test_bad_wall_spec_is_named(field, value):
    kwargs = dict(height=0.3, thickness=0.05, ray_geoms="mesh", segments_per_mesh=10, friction=0.5)
    kwargs[field] = value
    with pytest.raises(ValueError, match=f"walls.{field}"):
        WallSpec(**kwargs)


@pytest.mark.parametrize("ray_geoms", ["mesh", "box"])
def test_ray_mesh_bounds_hold_the_float32_triangles(ray_geoms):
    # mj_ray culls a mesh's float32 triangles with its bounding-volume tree and the geom's box;
    # a triangle outside its own boxes is invisible to rays through that part (f1exp.sim.scene).
    # Truth: the boxes recomputed here from the vertices MuJoCo stores.
    outer, island = circle(6.0, 120), star()
    model = RayScene([outer, island], WallSpec(0.3, THICKNESS, ray_geoms, 10, 0.5)).model
    assert model.nmesh > 0  # strips, or the prisms of the star's clipped tips
    for k in range(model.nmesh):
        verts = model.mesh_vert[
            model.mesh_vertadr[k] : model.mesh_vertadr[k] + model.mesh_vertnum[k]
        ]
        faces = model.mesh_face[
            model.mesh_faceadr[k] : model.mesh_faceadr[k] + model.mesh_facenum[k]
        ]
        adr, num = model.mesh_bvhadr[k], model.mesh_bvhnum[k]
        leaf = model.bvh_nodeid[adr : adr + num]
        boxes = model.bvh_aabb[adr : adr + num][leaf >= 0]
        tri = verts.astype(np.float64)[faces[leaf[leaf >= 0]]]  # (leaves, 3, 3)
        assert np.all(tri.min(axis=1) > boxes[:, :3] - boxes[:, 3:])
        assert np.all(tri.max(axis=1) < boxes[:, :3] + boxes[:, 3:])
        geom = np.flatnonzero(model.geom_dataid == k)[0]
        assert np.all(np.abs(verts) < model.geom_size[geom])
