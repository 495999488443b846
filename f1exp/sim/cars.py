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
    poses = np.ascontiguousarray(poses, dtype=np.float64).reshape(-1, 3)
    hl, hw = 0.5 * footprint.length, 0.5 * footprint.width
    return _corners(poses, hl, hw, footprint.center_offset)


@numba.njit(cache=True)
def _corners(poses, hl, hw, ahead):
    """(compiled: numpy's per-call cost on a few cars is ten times the arithmetic)"""
    out = np.empty((poses.shape[0], 4, 2))
    local = ((-hl, -hw), (hl, -hw), (hl, hw), (-hl, hw))
    for i in range(poses.shape[0]):
        c, s = math.cos(poses[i, 2]), math.sin(poses[i, 2])
        for k in range(4):
            lx, ly = local[k][0] + ahead, local[k][1]
            out[i, k, 0] = poses[i, 0] + c * lx - s * ly
            out[i, k, 1] = poses[i, 1] + s * lx + c * ly
    return out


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


def contact_reach(footprint: Footprint) -> float:
    """Two footprints whose centres lie farther apart than this (two circumradii) cannot touch:
    most pairs, most steps, need no further test."""
    return math.hypot(footprint.length, footprint.width)


def car_contacts(
    footprint: Footprint, poses: np.ndarray, speeds, fault_speed: float, corners=None
) -> list[list[Contact]]:
    """Per car, its contacts with the other cars at these base_link poses and signed speeds
    (velocity taken along the heading), each with its fault; `corners`: the footprints at the
    poses, if the caller has them."""
    poses = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
    ahead = footprint.center_offset
    heading = [(math.cos(yaw), math.sin(yaw)) for yaw in poses[:, 2].tolist()]
    centres = [
        (x + ahead * c, y + ahead * s)
        for (x, y), (c, s) in zip(poses[:, :2].tolist(), heading, strict=True)
    ]
    reach = contact_reach(footprint)
    found: list[list[Contact]] = [[] for _ in centres]
    for i in range(len(centres)):
        for j in range(i + 1, len(centres)):
            if math.dist(centres[i], centres[j]) > reach:
                continue
            corners = footprint_corners(footprint, poses) if corners is None else corners
            if rectangles_touch(corners[i], corners[j]):
                v_i, v_j = (speeds[i] * np.array(heading[i]), speeds[j] * np.array(heading[j]))
                fault_i = drives_into(np.array(centres[i]), v_i, np.array(centres[j]), fault_speed)
                fault_j = drives_into(np.array(centres[j]), v_j, np.array(centres[i]), fault_speed)
                found[i].append(Contact("car", j, fault_i))
                found[j].append(Contact("car", i, fault_j))
    return found


def lower_to_rectangles(
    ranges: np.ndarray,
    lidar,
    pose,
    corners: np.ndarray,
    angles: np.ndarray | None = None,
    skip: int = -1,
) -> np.ndarray:
    """`ranges` (m, one per beam of `lidar` from the sensor at base_link pose [x, y, yaw])
    lowered in place to each beam's nearest hit on the rectangles `corners` (k, 4, 2), but
    rectangle `skip` (the scanning car's own, when `corners` holds every car's)."""
    if len(corners) == 0:
        return ranges
    x, y, yaw = float(pose[0]), float(pose[1]), float(pose[2])
    angles = lidar.angles() if angles is None else angles
    px, py = x + lidar.offset * math.cos(yaw), y + lidar.offset * math.sin(yaw)
    _lower(ranges, angles, yaw, px, py, np.ascontiguousarray(corners, dtype=np.float64), skip)
    return ranges


@numba.njit(cache=True, error_model="numpy")
def _lower(out, angles, yaw, px, py, corners, skip):
    """Each beam (px, py) + t (cos, sin)(angle + yaw), t > 0, against each edge a + w (b - a),
    0 <= w <= 1. Only the beams whose angle falls in the rectangle's angular extent seen from
    the sensor are tested (the beams are evenly spaced: an index window), a few dozen of the
    1080 for a car ahead."""
    n = out.shape[0]
    a0, inc = angles[0], (angles[n - 1] - angles[0]) / (n - 1)
    reach = out.max()
    for r in range(corners.shape[0]):
        if r == skip:
            continue
        # Skip a rectangle beyond every beam's current reach (its bounding circle).
        cx = 0.25 * (corners[r, 0, 0] + corners[r, 1, 0] + corners[r, 2, 0] + corners[r, 3, 0])
        cy = 0.25 * (corners[r, 0, 1] + corners[r, 1, 1] + corners[r, 2, 1] + corners[r, 3, 1])
        radius = math.hypot(corners[r, 0, 0] - cx, corners[r, 0, 1] - cy)
        distance = math.hypot(cx - px, cy - py)
        if distance - radius >= reach:
            continue
        # The corners' bearings about the centre's (sensor frame, wrapped): the extent is
        # under pi wide from outside the rectangle; from inside its circle, every beam.
        centre, lo, hi, turns = 0.0, -math.pi, math.pi, 0
        if distance > radius:
            centre = math.atan2(cy - py, cx - px) - yaw
            centre = (centre + math.pi) % (2.0 * math.pi) - math.pi
            lo, hi, turns = 0.0, 0.0, 1  # the extent may lie a turn either way
            for k in range(4):
                d = math.atan2(corners[r, k, 1] - py, corners[r, k, 0] - px) - yaw - centre
                d = (d + math.pi) % (2.0 * math.pi) - math.pi
                lo, hi = min(lo, d), max(hi, d)
        for m in range(-turns, turns + 1):
            shift = 2.0 * math.pi * m
            i0 = max(0, int(math.floor((centre + shift + lo - a0) / inc)))
            i1 = min(n - 1, int(math.ceil((centre + shift + hi - a0) / inc)))
            for i in range(i0, i1 + 1):
                dx, dy = math.cos(angles[i] + yaw), math.sin(angles[i] + yaw)
                for k in range(4):
                    ax, ay = corners[r, k, 0] - px, corners[r, k, 1] - py
                    ex = corners[r, (k + 1) % 4, 0] - corners[r, k, 0]
                    ey = corners[r, (k + 1) % 4, 1] - corners[r, k, 1]
                    d_cross_e = dx * ey - dy * ex
                    if d_cross_e == 0.0:
                        continue  # along the edge: the neighbouring edges meet the beam
                    t = (ax * ey - ay * ex) / d_cross_e
                    w = (ax * dy - ay * dx) / d_cross_e
                    if 0.0 < t < out[i] and 0.0 <= w <= 1.0:
                        out[i] = t
