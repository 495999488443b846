"""The LiDAR caster a backend's `lidar_caster` setting names, shared by sim=mujoco and
sim=single_track: both cast against the same road-side wall faces (f1exp.sim.scene).

- `planar`: exact 2-D casting on the wall polylines (f1exp.sim.planar_rays, compiled), more than
  10x faster; within 1e-4 m of mujoco's scan (tests/sim/test_parity.py). Walls are vertical and
  the scan plane is horizontal, so nothing is lost on these tracks.
- `mujoco`: mj_multiRay on the wall-only MuJoCo ray scene (f1exp.sim.raycast), for scenes with
  more than walls.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from f1exp.sensors.lidar import LidarSensor

CASTERS = ("planar", "mujoco")


def build_caster(
    kind: str,
    wall_lines: Sequence[np.ndarray],
    ray_scene: Callable[[], object],
    lidar: LidarSensor,
    lidar_height: float,
    near_range: float | None,
):
    """An object with `cast(pose) -> ranges`; `ray_scene()` gives the backend's RayScene (built
    only when the mujoco caster needs it)."""
    if kind == "planar":
        from f1exp.sim.planar_rays import PlanarRayCaster

        return PlanarRayCaster(list(wall_lines), lidar)
    if kind == "mujoco":
        from f1exp.sim.raycast import RayCaster

        scene = ray_scene()
        return RayCaster(scene.model, scene.data, lidar, float(lidar_height), near_range)
    raise ValueError(f"sim.lidar_caster must be one of {list(CASTERS)}, got {kind!r}")
