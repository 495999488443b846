"""Cars among cars: what several cars on one track need from each other, in either backend.

- footprints: each car's body rectangle (vehicle.length x vehicle.width, `body_offset` ahead of
  base_link) at its pose;
- car-car contact: two rectangles touch or overlap unless a separating axis (one of the four
  edge normals) parts their shadows (`rectangles_touch`);
- fault: in a contact, a car is at fault when its velocity points into the other car: its
  component along the line from its footprint centre to the other's exceeds `fault_speed`
  (race.fault_speed, m/s: above a standing car's numerical creep). The rear car of a rear-end
  hit, both cars head on, neither of two cars placed side by side at rest;
- the LiDAR's view of the other cars: `lower_to_rectangles` shortens a scan's beams to their
  hits on other cars' footprints (vertical boxes, as the walls: the beams are horizontal and
  the bodies span the LiDAR's height), exact in 2-D.

`Contact` is what a backend reports per car and per step: its cause (`wall` or `car`), the other
car, and the fault.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from f1exp.sim.scene import Footprint

CAUSES = ("wall", "car")


@dataclass(frozen=True)
class Contact:
    """One contact of one car during a step (or at a reset)."""

    cause: str  # "wall" or "car"
    other: int | None = None  # the other car's index, for cause "car"
    at_fault: bool = True  # a wall contact is always the car's own

    def as_dict(self) -> dict:
        return {"cause": self.cause, "other": self.other, "at_fault": self.at_fault}


def footprint_corners(footprint: Footprint, poses: np.ndarray) -> np.ndarray:
    """World corners (cars, 4, 2), counter-clockwise, of the footprints at base_link poses."""
    poses = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
    hl, hw, ahead = 0.5 * footprint.length, 0.5 * footprint.width, footprint.center_offset
    local = np.array([[-hl, -hw], [hl, -hw], [hl, hw], [-hl, hw]]) + [ahead, 0.0]
    c, s = np.cos(poses[:, 2])[:, None], np.sin(poses[:, 2])[:, None]
    x = poses[:, :1] + c * local[:, 0] - s * local[:, 1]
    y = poses[:, 1:2] + s * local[:, 0] + c * local[:, 1]
    return np.stack([x, y], axis=-1)


def rectangles_touch(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether two rectangles (4, 2 corners each, in order round the edge) touch or overlap:
    no edge normal of either separates their shadows by more than zero."""
    for poly in (a, b):
        for k in range(4):
            edge = poly[(k + 1) % 4] - poly[k]
            normal = np.array([-edge[1], edge[0]])
            pa, pb = a @ normal, b @ normal
            if pa.max() < pb.min() or pb.max() < pa.min():
                return False
    return True


def drives_into(
    centre: np.ndarray, velocity: np.ndarray, other_centre: np.ndarray, fault_speed: float
) -> bool:
    """The fault rule: this car moves towards the other car faster than fault_speed (m/s)."""
    line = np.asarray(other_centre, dtype=np.float64) - np.asarray(centre, dtype=np.float64)
    length = float(np.hypot(*line))
    return length > 0.0 and float(np.dot(velocity, line)) / length > fault_speed


def car_contacts(
    footprint: Footprint, poses: np.ndarray, speeds, fault_speed: float, corners=None
) -> list[list[Contact]]:
    """Per car, its contacts with the other cars at these base_link poses and signed speeds
    (velocity taken along the heading), each with its fault; `corners`: the footprints at the
    poses, if the caller has them."""
    poses = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
    corners = footprint_corners(footprint, poses) if corners is None else corners
    centres = corners.mean(axis=1)
    velocity = np.asarray(speeds, dtype=np.float64)[:, None] * np.column_stack(
        [np.cos(poses[:, 2]), np.sin(poses[:, 2])]
    )
    # Footprints farther apart than two circumradii cannot touch: most pairs, most steps.
    reach = math.hypot(footprint.length, footprint.width)
    found: list[list[Contact]] = [[] for _ in poses]
    for i in range(len(poses)):
        for j in range(i + 1, len(poses)):
            if math.dist(centres[i], centres[j]) > reach:
                continue
            if rectangles_touch(corners[i], corners[j]):
                fault_i = drives_into(centres[i], velocity[i], centres[j], fault_speed)
                fault_j = drives_into(centres[j], velocity[j], centres[i], fault_speed)
                found[i].append(Contact("car", j, fault_i))
                found[j].append(Contact("car", i, fault_j))
    return found


def lower_to_rectangles(
    ranges: np.ndarray, lidar, pose, corners: np.ndarray, angles: np.ndarray | None = None
) -> np.ndarray:
    """`ranges` (m, one per beam of `lidar` from the sensor at base_link pose [x, y, yaw])
    lowered in place to each beam's nearest hit on the rectangles `corners` (k, 4, 2)."""
    if len(corners) == 0:
        return ranges
    x, y, yaw = (float(v) for v in pose)
    angles = lidar.angles() if angles is None else angles
    px, py = x + lidar.offset * math.cos(yaw), y + lidar.offset * math.sin(yaw)
    _lower(ranges, np.cos(angles + yaw), np.sin(angles + yaw), px, py,
           np.ascontiguousarray(corners, dtype=np.float64))  # fmt: skip
    return ranges


@numba.njit(cache=True, error_model="numpy")
def _lower(out, dx, dy, px, py, corners):
    """Each beam (px, py) + t (dx, dy), t > 0, against each edge a + w (b - a), 0 <= w <= 1."""
    for r in range(corners.shape[0]):
        # Skip a rectangle beyond every beam's current reach (its bounding circle).
        cx = 0.25 * (corners[r, 0, 0] + corners[r, 1, 0] + corners[r, 2, 0] + corners[r, 3, 0])
        cy = 0.25 * (corners[r, 0, 1] + corners[r, 1, 1] + corners[r, 2, 1] + corners[r, 3, 1])
        radius = math.hypot(corners[r, 0, 0] - cx, corners[r, 0, 1] - cy)
        if math.hypot(cx - px, cy - py) - radius >= out.max():
            continue
        for k in range(4):
            ax, ay = corners[r, k, 0] - px, corners[r, k, 1] - py
            ex = corners[r, (k + 1) % 4, 0] - corners[r, k, 0]
            ey = corners[r, (k + 1) % 4, 1] - corners[r, k, 1]
            a_cross_e = ax * ey - ay * ex
            for i in range(out.shape[0]):
                d_cross_e = dx[i] * ey - dy[i] * ex
                if d_cross_e == 0.0:
                    continue  # along the edge: the neighbouring edges meet the beam
                t = a_cross_e / d_cross_e
                w = (ax * dy[i] - ay * dx[i]) / d_cross_e
                if 0.0 < t < out[i] and 0.0 <= w <= 1.0:
                    out[i] = t
