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

from f1exp.sim.planar_rays import box_corners as _corners
from f1exp.sim.planar_rays import lower_to_boxes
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


def rectangles_touch(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether two rectangles (4, 2 corners each, in order round the edge) touch or overlap:
    no edge normal of either separates their shadows by more than zero."""
    a, b = (np.ascontiguousarray(r, dtype=np.float64) for r in (a, b))
    return bool(_touch(a, b))


@numba.njit(cache=True)
def _touch(a, b):
    for poly in (a, b):
        for k in range(4):
            nx = -(poly[(k + 1) % 4, 1] - poly[k, 1])
            ny = poly[(k + 1) % 4, 0] - poly[k, 0]
            a_lo, a_hi, b_lo, b_hi = np.inf, -np.inf, np.inf, -np.inf
            for m in range(4):
                pa = a[m, 0] * nx + a[m, 1] * ny
                pb = b[m, 0] * nx + b[m, 1] * ny
                a_lo, a_hi = min(a_lo, pa), max(a_hi, pa)
                b_lo, b_hi = min(b_lo, pb), max(b_hi, pb)
            if a_hi < b_lo or b_hi < a_lo:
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
    footprint: Footprint, poses: np.ndarray, speeds, fault_speed: float
) -> list[list[Contact]]:
    """Per car, its contacts with the other cars at these base_link poses and signed speeds
    (velocity taken along the heading), each with its fault."""
    poses = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
    motion = np.ascontiguousarray(np.column_stack([poses, np.asarray(speeds, np.float64)]))
    _, codes, touching = fleet_contacts(motion, *body_numbers(footprint), fault_speed)
    return contacts_from_codes(codes, touching)


def body_numbers(footprint: Footprint) -> tuple[float, float, float, float]:
    """(half length, half width, centre ahead of base_link, contact reach): fleet_contacts'."""
    return (0.5 * footprint.length, 0.5 * footprint.width, footprint.center_offset,
            contact_reach(footprint))  # fmt: skip


def contacts_from_codes(codes: np.ndarray, touching: int) -> list[list[Contact]]:
    """fleet_contacts' codes as each car's Contact list."""
    found: list[list[Contact]] = [[] for _ in range(len(codes))]
    if touching:  # most steps none: no Python loop over the pairs
        for i, j in zip(*np.nonzero(codes), strict=True):
            found[i].append(Contact("car", int(j), bool(codes[i, j] == AT_FAULT)))
    return found


TOUCHING, AT_FAULT = 1, 2  # fleet_contacts' codes (0: apart)


@numba.njit(cache=True)
def fleet_contacts(motion, hl, hw, ahead, reach, fault_speed):
    """(corners, codes, count) for cars at `motion` (cars, 4: base_link x, y, yaw and the
    signed speed; one array, as a fleet builds it from its states each step): the
    footprints (footprint_corners), codes[i, j] TOUCHING or AT_FAULT (car i drives into car j:
    drives_into) for each touching pair and 0 elsewhere, and the number of touching pairs.
    One compiled call: in Python the pairs cost more per step than the rest of a race's
    contact handling."""
    n, poses = motion.shape[0], motion  # _corners reads columns 0-2
    corners = _corners(poses, hl, hw, ahead)
    codes = np.zeros((n, n), np.int8)
    cx, cy = np.empty(n), np.empty(n)
    for i in range(n):
        cx[i] = poses[i, 0] + ahead * math.cos(poses[i, 2])
        cy[i] = poses[i, 1] + ahead * math.sin(poses[i, 2])
    count = 0
    for i in range(n):
        for j in range(i + 1, n):
            lx, ly = cx[j] - cx[i], cy[j] - cy[i]
            length = math.hypot(lx, ly)
            if length > reach or not _touch(corners[i], corners[j]):
                continue
            count += 1
            codes[i, j], codes[j, i] = TOUCHING, TOUCHING
            if length > 0.0:
                ci, si = math.cos(poses[i, 2]), math.sin(poses[i, 2])
                cj, sj = math.cos(poses[j, 2]), math.sin(poses[j, 2])
                if motion[i, 3] * (ci * lx + si * ly) / length > fault_speed:
                    codes[i, j] = AT_FAULT
                if -motion[j, 3] * (cj * lx + sj * ly) / length > fault_speed:
                    codes[j, i] = AT_FAULT
    return corners, codes, count


def lower_to_rectangles(
    ranges: np.ndarray,
    lidar,
    pose,
    corners: np.ndarray,
    directions: np.ndarray | None = None,
    skip: int = -1,
) -> np.ndarray:
    """`ranges` (m, one per beam of `lidar` from the sensor at base_link pose [x, y, yaw])
    lowered in place to each beam's nearest hit on the rectangles `corners` (k, 4, 2), but
    rectangle `skip` (the scanning car's own, when `corners` holds every car's); `directions`:
    beam_directions(lidar), if the caller keeps it."""
    if len(corners) == 0:
        return ranges
    x, y, yaw = float(pose[0]), float(pose[1]), float(pose[2])
    directions = beam_directions(lidar) if directions is None else directions
    px, py = x + lidar.offset * math.cos(yaw), y + lidar.offset * math.sin(yaw)
    boxes = np.ascontiguousarray(corners, dtype=np.float64)
    a0, inc = -0.5 * lidar.fov, lidar.angle_increment
    lower_to_boxes(ranges, directions, a0, inc, yaw, px, py, boxes, skip)
    return ranges


def beam_directions(lidar) -> np.ndarray:
    """(2, beams): each beam's unit direction in the sensor frame."""
    angles = lidar.angles()
    return np.ascontiguousarray(np.stack([np.cos(angles), np.sin(angles)]))
