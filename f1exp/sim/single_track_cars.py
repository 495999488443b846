"""sim=single_track with several cars: independent single-track dynamics on shared walls.

Each car is a SingleTrackBackend twin (its own state and steering delay; walls, caster and
model shared). Per step every car advances its control period alone (wall contacts as for one
car), then the footprints are tested against each other at the period's end (f1exp.sim.cars,
separating axes, compiled for all pairs at once). With the planar caster every car's scan, the
other cars' bodies included, comes from one compiled call per step, made at the first scan
asked for (PlanarRayCaster.cast_many). The model has no contact forces, so a car at fault in
a car-car contact is put back at its pose from the start of the step, at rest: it cannot drive
through the other car, which goes on. (At the period's end only: cars closing faster than a
footprint's length per control period, 14 m/s at 25 Hz, could pass through each other unseen.)
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from f1exp.sim.base import CarState
from f1exp.sim.cars import (
    AT_FAULT,
    Contact,
    beam_directions,
    body_numbers,
    contacts_from_codes,
    fleet_contacts,
    footprint_corners,
    lower_to_rectangles,
)
from f1exp.sim.fleet import Fleet
from f1exp.sim.planar_rays import PlanarRayCaster
from f1exp.sim.single_track import SingleTrackBackend


class SingleTrackCars(Fleet):
    def __init__(self, first: SingleTrackBackend, count: int, fault_speed: float) -> None:
        self.cars = [first, *(first.twin() for _ in range(count - 1))]
        self.count, self.control_dt = count, first.control_dt
        self.footprint = first.vehicle.footprint
        self._body = body_numbers(self.footprint)
        self.lidar = first.rays.lidar
        self._directions = beam_directions(self.lidar)
        self._contacts: list[list[Contact]] = [[] for _ in self.cars]
        self._none = [False] * count  # no car at fault: most steps
        self._faults = self._none
        self.fault_speed = float(fault_speed)
        self._batched = isinstance(first.rays, PlanarRayCaster)  # else one cast per car
        self._scans: np.ndarray | None = None  # this step's, cast at the first scan() call

    def reset(self, poses: Sequence, speeds: Sequence[float] | None = None) -> list[CarState]:
        speeds = [0.0] * self.count if speeds is None else list(speeds)
        if len(poses) != self.count or len(speeds) != self.count:
            raise ValueError(f"a reset needs {self.count} poses and speeds (race.cars)")
        states = [car.reset(p, speed=s) for car, p, s in zip(self.cars, poses, speeds, strict=True)]
        self._contacts = self._find_contacts(states)
        return states

    def step(self, commands: Sequence[tuple[float, float]]) -> list[CarState]:
        if len(commands) != self.count:
            raise ValueError(f"a step needs {self.count} (steer, speed) commands (race.cars)")
        before = [car.model_state for car in self.cars]
        states = [car.step(*c) for car, c in zip(self.cars, commands, strict=True)]
        self._contacts = self._find_contacts(states)
        for i, fault in enumerate(self._faults):
            if fault:
                self.cars[i].halt(before[i])
                states[i] = self.cars[i].state
                self._corners[i] = footprint_corners(self.footprint, states[i].pose)[0]
        return states

    def scan(self, car: int) -> np.ndarray:
        if self._batched:
            if self._scans is None:
                poses = [backend.base_link() for backend in self.cars]
                self._scans = self.cars[0].rays.cast_many(poses, self._corners)
            return self._scans[car].copy()  # the caller's to keep or change
        backend = self.cars[car]
        pose = backend.base_link()
        ranges = backend.rays.cast(pose)
        return lower_to_rectangles(ranges, self.lidar, pose, self._corners, self._directions, car)

    def state(self, car: int) -> CarState:
        return self.cars[car].state

    def contacts(self, car: int) -> list[Contact]:
        return list(self._contacts[car])

    def wall_contact(self, car: int) -> bool:
        return self.cars[car].collision

    def at_fault(self, car: int) -> bool:
        return self._faults[car]

    def set_vehicle(self, car: int, vehicle) -> None:
        self.cars[car].set_vehicle(vehicle)

    def _find_contacts(self, states: list[CarState]) -> list[list[Contact]]:
        self._scans = None  # the cars moved
        poses = np.array([(s.x, s.y, s.yaw) for s in states])
        speeds = np.array([s.speed for s in states])
        # the footprints are the scans' boxes too
        self._corners, codes, touching = fleet_contacts(
            poses, speeds, *self._body, self.fault_speed
        )
        self._faults = (codes == AT_FAULT).any(axis=1).tolist() if touching else self._none
        found = contacts_from_codes(codes, touching)
        for car, hits in zip(self.cars, found, strict=True):
            if car.collision:
                hits.insert(0, Contact("wall"))
        return found
