"""The simulated LiDAR: all beams cast by `mujoco.mj_multiRay` from the sensor point.

Looping `mj_ray` per beam, or one rangefinder sensor per beam, costs a Python call or a sensor
evaluation per beam (mujoco #969); `mj_multiRay` casts all beams from one point in C. Rays only see
the scene's RAY_GROUP, so the car never hits its own rays whatever bodies it is made of.

mj_multiRay drops every geom whose bounding sphere lies beyond its `cutoff`, and then still tests
each ray against each remaining geom. On a 2 m wide road most beams hit a wall within a few metres,
so the cast runs in two calls: every beam with cutoff `near_range`, then only the beams that found
nothing that near, with cutoff max_range. The result is exact either way: a hit at distance
<= near_range cannot be beaten by a geom that lies wholly beyond near_range.
"""

from __future__ import annotations

import mujoco
import numpy as np

from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.scene import ray_geomgroup


class RayCaster:
    """Exact horizontal ranges (m) of the LiDAR's beams from a pose, capped at max_range.

    The sensor sits `lidar.offset` ahead of base_link at `height` above the ground; beam i points
    at lidar.angles()[i] from the heading (beam 0 at -fov/2, to the right).
    `data` must hold current geom poses (after mj_kinematics / mj_forward / mj_step1).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        lidar: LidarSensor,
        height: float,
        near_range: float | None,
    ):
        if height <= 0:
            raise ValueError(f"lidar_height must be > 0 m, got {height}")
        if near_range is not None and near_range <= 0:
            raise ValueError(f"lidar_near_range must be > 0 m or null, got {near_range}")
        self.model, self.data, self.lidar, self.height = model, data, lidar, height
        # A near stage at or beyond max range would only repeat the full cast.
        self.near_range = near_range if near_range and near_range < lidar.max_range else None
        angles = lidar.angles()
        self._cos, self._sin = np.cos(angles), np.sin(angles)
        self._vec = np.zeros((lidar.beams, 3))
        self._dist = np.zeros(lidar.beams)
        self._geomid = np.zeros(lidar.beams, dtype=np.int32)
        self._group = ray_geomgroup()
        self._point = np.zeros(3)

    def sensor_point(self, pose: np.ndarray) -> np.ndarray:
        """Where the beams start, world frame (3,)."""
        x, y, yaw = (float(v) for v in pose)
        c, s = np.cos(yaw), np.sin(yaw)
        return np.array([x + self.lidar.offset * c, y + self.lidar.offset * s, self.height])

    def cast(self, pose: np.ndarray) -> np.ndarray:
        """Ranges (beams,) from the sensor at pose [x, y, yaw]; no hit reads as max_range."""
        self._point[:] = self.sensor_point(pose)
        c, s = np.cos(float(pose[2])), np.sin(float(pose[2]))
        # Heading rotated by each beam angle, by the angle-sum identities (no trig per beam).
        self._vec[:, 0] = c * self._cos - s * self._sin
        self._vec[:, 1] = s * self._cos + c * self._sin
        max_range = self.lidar.max_range
        if self.near_range is None:
            self._multi_ray(self._vec, self._dist, self._geomid, max_range)
        else:
            self._multi_ray(self._vec, self._dist, self._geomid, self.near_range)
            far = (self._dist < 0.0) | (self._dist > self.near_range)
            if far.any():
                dist = np.empty(int(far.sum()))
                self._multi_ray(self._vec[far], dist, np.empty(len(dist), np.int32), max_range)
                self._dist[far] = dist
        return np.where(self._dist < 0.0, max_range, np.minimum(self._dist, max_range))

    def _multi_ray(self, vec: np.ndarray, dist: np.ndarray, geomid: np.ndarray, cutoff: float):
        mujoco.mj_multiRay(
            self.model,
            self.data,
            self._point,
            np.ascontiguousarray(vec).reshape(-1),
            self._group,
            1,  # flg_static: walls are static geoms
            -1,  # bodyexclude: none (the geom group already hides the car)
            geomid,
            dist,
            None,
            len(dist),
            cutoff,
        )
