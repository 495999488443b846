"""The track's walls as MuJoCo models: what every backend ray-casts and collides against.

Walls are closed polylines (the road boundary, e.g. `Track.left_wall`, `Track.right_wall`). They
are compiled into two models, because each job is fastest alone:

- the collision model (`collision_xml`): the ground plane, the walls' solid pieces (wall_pieces.py:
  a box of the wall thickness behind each segment, clipped at sharp corners) and the backend's
  bodies. Sleeping is enabled so that MuJoCo skips the static walls in kinematics (otherwise
  about 9 ns per wall geom per physics step).
- the ray model (`RayScene`): the walls alone, because mj_multiRay loops over every geom of its
  model for every ray, even over geoms its group mask excludes. With `ray_geoms="mesh"` it holds
  runs of `segments_per_mesh` segments as vertical strips of triangles on the polyline (MuJoCo
  casts rays against a mesh's triangles, exact; it would collide against the convex hull, so
  these strips are for rays only). Their contype is 0 but their conaffinity is RAY_BIT, a bit no
  contype has: MuJoCo builds a body's bounding-volume hierarchy only over geoms that can collide,
  and without it mj_multiRay culls nothing (no per-geom bounding angles, no range cutoff).
  With `ray_geoms="box"` the ray model holds the solid pieces instead. bench_sim measures both.

Rays must not slip between triangles, and MuJoCo's float32 mesh vertices open two kinds of
cracks (a beam through or within ~1e-7 m of a vertex read past the wall, e.g. 8.6 m for 0.8 m):
- inside a mesh: MuJoCo builds a mesh's bounding-volume tree (and the geom's bounding box) from
  its double vertices, then narrows the vertices to float32, and mj_ray tests the float32
  triangles against the double boxes. A triangle pokes out of its own box by up to half a float32
  ulp; a ray through that sliver is culled by the box of the triangle it meets, while the
  neighbour's box admits it but the neighbour's triangle does not. `_pad_mesh_bounds` grows every
  box of the ray model's meshes by a full ulp of the mesh's largest coordinate, after compiling.
- between two strips: each mesh's vertices are rounded in its own frame, so neighbouring strips
  meet at their shared vertex only to float32 precision (a gap or an overlap). Each strip
  therefore runs on a sliver into the next strip's first segment (`_seam_overlap`), across the
  seam to where the next strip covers the wall with a triangle's inside; the last strip so
  overlaps the first, across the polyline's closing vertex. The sliver lies on the wall line.
  Each strip's vertices are written relative to its first point (the geom's position, kept in
  double), so float32 rounds them at the strip's scale, not at the track's (about 0.1 um on a
  2.5 m strip, against 1 um 30 m from the world origin).

Geom groups keep the car out of its own rays: rays see only RAY_GROUP. Contact bits: WHEEL_BIT
pairs wheels with the ground, BODY_BIT pairs the car's body (or a footprint) with walls.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from f1exp.sim.wall_pieces import away_from_road, validate_walls, wall_pieces

GROUND_GROUP, RAY_GROUP, WALL_GROUP, CAR_GROUP = 0, 1, 2, 3
WHEEL_BIT, BODY_BIT, RAY_BIT = 1, 2, 4
RAY_GEOMS = ("mesh", "box")
# MuJoCo tests a ray against a mesh's bounding-volume tree with a strict slab test, which rejects
# boxes of zero thickness: a face lying in a coordinate plane of the mesh frame (a straight wall
# strip, a side of a prism) would be invisible to rays. Leaning each strip's top edge back by
# _STRIP_LEAN (m), and shrinking each prism's top outline by _PRISM_TAPER (relative), gives every
# face a thickness; at sensor height a face moves by less than a micrometre.
_STRIP_LEAN = 1e-7
_PRISM_TAPER = 1e-5
# Float32 ulps (relative to a strip's extent) by which a strip runs into the next one. A strip's
# coordinates are at most its extent in magnitude, and MuJoCo rounds them to float32 twice (on
# parsing, and after moving them to the mesh's inertial frame), each time by at most half an ulp
# per coordinate: two strips' copies of a shared vertex lie at most 2 sqrt(3) ulps apart. 8
# leaves a margin (2.5 um on the default 2.5 m strips).
_SEAM_ULPS = 8.0


@dataclass(frozen=True)
class WallSpec:
    """How walls are built (values in conf/sim/*.yaml under `walls`)."""

    height: float  # m above the ground
    thickness: float  # m, measured away from the road
    ray_geoms: str  # "mesh" (merged ray-only strips) or "box" (rays hit the collision boxes)
    segments_per_mesh: int  # polyline segments merged into one ray mesh
    friction: float  # car body against wall

    def __post_init__(self) -> None:
        if self.height <= 0 or self.thickness <= 0:
            raise ValueError(
                f"walls.height and walls.thickness must be > 0, got {self.height}, {self.thickness}"
            )
        if self.ray_geoms not in RAY_GEOMS:
            raise ValueError(f"walls.ray_geoms must be one of {RAY_GEOMS}, got {self.ray_geoms!r}")
        if self.segments_per_mesh < 1:
            raise ValueError(f"walls.segments_per_mesh must be >= 1, got {self.segments_per_mesh}")
        if self.friction < 0:
            raise ValueError(f"walls.friction must be >= 0, got {self.friction}")


@dataclass(frozen=True)
class Footprint:
    """The car's body as a rectangle in base_link's frame (x forward, y left)."""

    length: float  # m
    width: float  # m
    center_offset: float  # m from base_link (rear axle) forward to the rectangle's centre

    def corners(self, pose: np.ndarray) -> np.ndarray:
        """World corners (4, 2), counter-clockwise, of the footprint at pose [x, y, yaw]."""
        hl, hw = 0.5 * self.length, 0.5 * self.width
        local = np.array([[-hl, -hw], [hl, -hw], [hl, hw], [-hl, hw]]) + [self.center_offset, 0]
        c, s = np.cos(pose[2]), np.sin(pose[2])
        return local @ np.array([[c, s], [-s, c]]) + np.asarray(pose[:2])


def _fmt(values: np.ndarray) -> str:
    return " ".join(f"{v:.12g}" for v in np.ravel(values))


def _piece_geoms(
    p: np.ndarray, n: np.ndarray, spec: WallSpec, group: int, tag: str
) -> tuple[list[str], list[str]]:
    """(mesh assets, geoms) of a wall's solid pieces: boxes, and convex prisms where clipped."""
    pieces = wall_pieces(p, n, spec.thickness, tag)
    ht, hh = 0.5 * spec.thickness, 0.5 * spec.height
    common = (
        f'group="{group}" contype="0" conaffinity="{BODY_BIT}" friction="{spec.friction:.12g} 0 0"'
    )
    geoms = [
        f'<geom name="{tag}_{k}" type="box" pos="{c[0]:.12g} {c[1]:.12g} {hh:.12g}" '
        f'size="{L:.12g} {ht:.12g} {hh:.12g}" euler="0 0 {th:.12g}" {common}/>'
        for k, c, L, th in zip(
            pieces.box_index, pieces.box_center, pieces.box_half_length, pieces.box_yaw, strict=True
        )
    ]
    assets = []
    for k, poly in zip(pieces.poly_index, pieces.polygons, strict=True):
        # The top outline shrinks towards the centroid by _PRISM_TAPER (relative) so that no side
        # face is exactly vertical: see _STRIP_LEAN for why a face must not be axis-aligned.
        top = poly + _PRISM_TAPER * (poly.mean(axis=0) - poly)
        verts = np.vstack(
            [
                np.hstack([poly, np.zeros((len(poly), 1))]),
                np.hstack([top, np.full((len(poly), 1), spec.height)]),
            ]
        )
        assets.append(f'<mesh name="{tag}_{k}" vertex="{_fmt(verts)}"/>')
        geoms.append(f'<geom name="{tag}_{k}" type="mesh" mesh="{tag}_{k}" {common}/>')
    return assets, geoms


def _strip_mesh(chain: np.ndarray, normals: np.ndarray, spec: WallSpec) -> tuple[str, str]:
    """A vertical strip of 2 triangles per segment over a chain of points, as MJCF text.

    `normals` (per point, away from the road) lean the top edge back by _STRIP_LEAN and place one
    extra vertex, referenced by no triangle, a wall thickness behind the strip: it gives the
    compiler's convex hull (computed for every mesh that may collide) a volume.
    """
    k1 = len(chain)
    bottom = np.hstack([chain, np.zeros((k1, 1))])
    top = np.hstack([chain + _STRIP_LEAN * normals, np.full((k1, 1), spec.height)])
    mid = k1 // 2
    behind = np.append(chain[mid] + spec.thickness * normals[mid], 0.5 * spec.height)
    verts = np.vstack([bottom, top, behind])
    i = np.arange(k1 - 1)
    faces = np.vstack([np.stack([i, i + 1, i + 1 + k1], 1), np.stack([i, i + 1 + k1, i + k1], 1)])
    return _fmt(verts), " ".join(map(str, faces.ravel()))


def _seam_overlap(runs: list[np.ndarray], p: np.ndarray, spec: WallSpec) -> float:
    """How far (m) a strip must run into the next one to bridge their float32 seam (the
    strips' extents: the diagonal of a run's bounding box, wall height included, plus the
    thickness that the hull vertex behind it adds)."""
    extent = max(
        float(np.linalg.norm([*np.ptp(p[idx], axis=0), spec.height])) + spec.thickness
        for idx in runs
    )
    return _SEAM_ULPS * float(np.finfo(np.float32).eps) * extent


def _ray_meshes(p: np.ndarray, n: np.ndarray, spec: WallSpec, tag: str) -> tuple[list, list]:
    """Ray-only strips over runs of `segments_per_mesh` segments, each running on a sliver into
    the next one's first segment (module docstring): (asset XML, geom XML)."""
    m = len(p)
    vn = n + np.roll(n, 1, axis=0)  # point normals: mean of the two adjacent segments' normals
    vn /= np.maximum(np.hypot(*vn.T), np.finfo(float).tiny)[:, None]
    # Each run's points, plus the far end of the next segment (modulo m: the last run ends at
    # the first point and goes on into the first segment).
    runs = [
        np.arange(start, min(start + spec.segments_per_mesh, m) + 2) % m
        for start in range(0, m, spec.segments_per_mesh)
    ]
    overlap = _seam_overlap(runs, p, spec)
    assets, geoms = [], []
    for c, idx in enumerate(runs):
        origin = p[idx[0]]
        chain, normals = p[idx] - origin, vn[idx]
        seam, after = chain[-2], chain[-1] - chain[-2]
        part = overlap / float(np.hypot(*after))
        if part < 1.0:  # else the whole next segment
            chain[-1] = seam + part * after
            normals[-1] = n[idx[-2]]  # a point inside that segment leans along its normal
        verts, faces = _strip_mesh(chain, normals, spec)
        name = f"{tag}_strip_{c}"
        assets.append(f'<mesh name="{name}" vertex="{verts}" face="{faces}" inertia="shell"/>')
        geoms.append(
            f'<geom name="{name}" type="mesh" mesh="{name}" pos="{_fmt(origin)} 0" '
            f'group="{RAY_GROUP}" contype="0" conaffinity="{RAY_BIT}" rgba=".5 .5 .55 1"/>'
        )
    return assets, geoms


def ray_scene_xml(walls: Sequence[np.ndarray], spec: WallSpec) -> str:
    """An MJCF model of the walls as ray geoms (strips or boxes) and nothing else."""
    polys = validate_walls(walls)
    assets, geoms = [], []
    for i, (p, n) in enumerate(zip(polys, away_from_road(polys), strict=True)):
        tag = f"wall{i}"
        if spec.ray_geoms == "mesh":
            a, g = _ray_meshes(p, n, spec, tag)
        else:
            a, g = _piece_geoms(p, n, spec, RAY_GROUP, tag)
        assets += a
        geoms += g
    return (
        f'<mujoco model="f1exp_rays"><compiler angle="radian"/><asset>{"".join(assets)}</asset>'
        f"<worldbody>{''.join(geoms)}</worldbody></mujoco>"
    )


def collision_xml(
    walls: Sequence[np.ndarray],
    spec: WallSpec,
    *,
    ground_friction: float,
    option: str = "",
    bodies: str = "",
    actuators: str = "",
    sensors: str = "",
) -> str:
    """The collision model: ground, wall pieces and the backend's bodies.

    `option` holds attributes of MJCF <option> (timestep, integrator, gravity, ...). The ground
    plane sits in a static body of its own: MuJoCo filters collision candidates per body pair
    first, so the wheels (which touch only the ground) never search the walls' bounding-volume
    tree in the world body (measured: mj_collision 8 us -> 2 us on the oval).
    """
    polys = validate_walls(walls)
    assets, geoms = [], []
    for i, (p, n) in enumerate(zip(polys, away_from_road(polys), strict=True)):
        a, g = _piece_geoms(p, n, spec, WALL_GROUP, f"wall{i}")
        assets += a
        geoms += g
    wall_geoms = "\n".join(geoms)
    return f"""<mujoco model="f1exp_track">
  <compiler angle="radian" autolimits="true"/>
  <option {option}><flag sleep="enable"/></option>
  <asset>{"".join(assets)}</asset>
  <worldbody>
    <body name="ground"><geom name="ground" type="plane" size="0 0 1" group="{GROUND_GROUP}"
      contype="0" conaffinity="{WHEEL_BIT}" friction="{ground_friction:.12g} 0 0"/></body>
    {wall_geoms}
    {bodies}
  </worldbody>
  <actuator>{actuators}</actuator>
  <sensor>{sensors}</sensor>
</mujoco>"""


def ray_geomgroup() -> np.ndarray:
    """The geomgroup mask for mj_multiRay: walls only."""
    mask = np.zeros(6, dtype=np.uint8)
    mask[RAY_GROUP] = 1
    return mask


def _pad_mesh_bounds(model: mujoco.MjModel) -> None:
    """Grow the bounds that mj_ray culls a mesh's triangles with until they hold the triangles.

    MuJoCo computes them from the double vertices before narrowing those to float32 (mjCMesh's
    processing in user_mesh.cc), so a float32 triangle may lie outside them by half an ulp of
    its coordinates: see the module docstring. The padding is a full float32 ulp bound of the
    mesh's largest coordinate: each mesh's bounding-volume tree (`bvh_aabb`: centre and half
    sizes in the mesh frame) and, for each mesh geom, the box mj_rayMesh tests first
    (`geom_size`), the box mj_multiRay derives bounding angles from (`geom_aabb`) and the
    bounding sphere of its cutoff test (`geom_rbound`).
    """
    eps = float(np.finfo(np.float32).eps)
    pad = np.zeros(model.nmesh)
    for k in range(model.nmesh):
        adr, num = model.mesh_vertadr[k], model.mesh_vertnum[k]
        pad[k] = eps * float(np.abs(model.mesh_vert[adr : adr + num]).max())
        bvh = model.mesh_bvhadr[k]
        model.bvh_aabb[bvh : bvh + model.mesh_bvhnum[k], 3:] += pad[k]
    for g in np.flatnonzero(model.geom_type == mujoco.mjtGeom.mjGEOM_MESH):
        grow = pad[model.geom_dataid[g]]
        model.geom_size[g] += grow
        model.geom_aabb[g, 3:] += grow
        model.geom_rbound[g] += np.sqrt(3.0) * grow


class RayScene:
    """The compiled ray scene; its geoms are static, so one mj_kinematics places them for good."""

    def __init__(self, walls: Sequence[np.ndarray], spec: WallSpec):
        self.spec = spec
        self.model = mujoco.MjModel.from_xml_string(ray_scene_xml(walls, spec))
        _pad_mesh_bounds(self.model)
        self.data = mujoco.MjData(self.model)
        mujoco.mj_kinematics(self.model, self.data)


class WallScene:
    """Walls for backends that integrate their own dynamics: rays plus a footprint check.

    `footprint_collides(pose)` moves a box of the footprint to the pose and asks MuJoCo's collision
    detection whether it touches a wall box. The box hangs on a free joint that is never simulated:
    a mocap body would count as welded to the world, and MuJoCo skips world-vs-world pairs.
    `rays` is the RayScene to build a RayCaster on. With `contact_margin` (m) a 2-D test
    (wall_proximity.py) answers first wherever every wall is farther than that from the
    footprint, and MuJoCo only near a wall: the same answers, without MuJoCo's cost per check.
    """

    def __init__(
        self,
        walls: Sequence[np.ndarray],
        spec: WallSpec,
        footprint: Footprint,
        contact_margin: float | None = None,
    ):
        self.footprint = footprint
        self.proximity = None
        if contact_margin is not None:
            from f1exp.sim.wall_proximity import WallProximity  # compiled: numba on demand

            self.proximity = WallProximity(walls, spec.thickness, footprint, contact_margin)
        self.rays = RayScene(walls, spec)
        hz = 0.25 * spec.height  # half height: any box inside the wall's height band overlaps it
        body = (
            f'<body name="footprint" sleep="never"><freejoint name="footprint"/>'
            f'<geom name="footprint" type="box" '
            f'pos="{footprint.center_offset:.12g} 0 {0.5 * spec.height:.12g}" '
            f'size="{0.5 * footprint.length:.12g} {0.5 * footprint.width:.12g} {hz:.12g}" '
            f'group="{CAR_GROUP}" contype="{BODY_BIT}" conaffinity="0"/></body>'
        )
        xml = collision_xml(walls, spec, ground_friction=spec.friction, bodies=body)
        self.model = mujoco.MjModel.from_xml_string(xml)
        self.data = mujoco.MjData(self.model)
        self._qpos = self.model.joint("footprint").qposadr[0]
        mujoco.mj_forward(self.model, self.data)

    def footprint_collides(self, pose: np.ndarray) -> bool:
        """Whether the footprint at pose [x, y, yaw] overlaps or touches any wall."""
        x, y, yaw = (float(v) for v in pose)
        if self.proximity is not None and not self.proximity.near(x, y, yaw):
            return False
        q = self._qpos
        self.data.qpos[q : q + 7] = (x, y, 0.0, math.cos(0.5 * yaw), 0.0, 0.0, math.sin(0.5 * yaw))
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_collision(self.model, self.data)
        return self.data.ncon > 0
