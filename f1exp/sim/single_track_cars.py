"""sim=single_track with several cars: independent single-track dynamics on shared walls.

Each car is a SingleTrackBackend twin (its own state and steering delay; walls, caster and model
shared). Per step every car advances its control period alone (wall contacts as for one car), then
the footprints are tested against each other at the period's end (f1exp.sim.cars, separating axes,
compiled for all pairs at once), unless no two cars are within reach of each other (most steps: a
distance test in Python, and the caster makes the body boxes itself). With the planar caster every
car's scan, the other cars' bodies included, comes from one compiled call per step, made at the
first scan asked for (PlanarRayCaster.cast_many). The model has no contact forces, so a car at fault
in a car-car contact is put back at its pose from the start of the step, at rest: it cannot drive
through the other car, which goes on. (At the period's end only: cars closing faster than a
footprint's length per control period, 14 m/s at 25 Hz, could pass through each other unseen.)
"""

from __future__ import annotations

import math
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

# Up to this many cars (6 pairs) the pair-distance test in Python costs less than the
# compiled contact call it saves; beyond, the compiled test runs every step.
PAIR_TEST_CARS = 4


class SingleTrackCars(Fleet):
    def __init__(self, first: SingleTrackBackend, count: int, fault_speed: float) -> None:
        self.cars = [first, *(first.twin() for _ in range(count - 1))]
        self.count, self.control_dt = count, first.control_dt
        self.footprint = first.vehicle.footprint
        self._body = body_numbers(self.footprint)
        self.lidar = first.rays.lidar
        self._directions = beam_directions(self.lidar)
        self._codes, self._touching = np.zeros((count, count), np.int8), 0
        self._none = [False] * count  # no car at fault: most steps
        self._faults = self._none
        self.fault_speed = float(fault_speed)
        self._batched = isinstance(first.rays, PlanarRayCaster)  # else one cast per car
        self._scans: np.ndarray | None = None  # this step's, cast at the first scan() call
        self._corners: np.ndarray | None = None  # the footprints, made when needed
        # Cars whose base_links lie farther apart than this cannot touch (their footprints'
        # centres are within `reach` of each other when they do): most steps, no contact test.
        _, _, ahead, reach = self._body
        self._apart = reach + 2.0 * abs(ahead)

    def reset(self, poses: Sequence, speeds: Sequence[float] | None = None) -> list[CarState]:
        speeds = [0.0] * self.count if speeds is None else list(speeds)
        if len(poses) != self.count or len(speeds) != self.count:
            raise ValueError(f"a reset needs {self.count} poses and speeds (race.cars)")
        states = [car.reset(p, speed=s) for car, p, s in zip(self.cars, poses, speeds, strict=True)]
        self._find_contacts(states)
        return states

    def step(self, commands: Sequence[tuple[float, float]]) -> list[CarState]:
        if len(commands) != self.count:
            raise ValueError(f"a step needs {self.count} (steer, speed) commands (race.cars)")
        before = [car.model_state for car in self.cars]
        states = [car.step(*c) for car, c in zip(self.cars, commands, strict=True)]
        self._find_contacts(states)
        for i, fault in enumerate(self._faults):
            if fault:
                self.cars[i].halt(before[i])
                states[i] = self.cars[i].state
                self._corners[i] = footprint_corners(self.footprint, states[i].pose)[0]
        return states

    def scan(self, car: int) -> np.ndarray:
        if self._batched:
            return self._cast_all()[car].copy()  # the caller's to keep or change
        backend = self.cars[car]
        pose = backend.base_link()
        ranges = backend.rays.cast(pose)
        return lower_to_rectangles(ranges, self.lidar, pose, self.corners, self._directions, car)

    def scans(self, cars: Sequence[int]) -> np.ndarray:
        if self._batched:
            scans = self._cast_all()  # the fleet's own: the caller reads it (Fleet.scans)
            return scans if len(cars) == self.count else scans[list(cars)]
        return super().scans(cars)

    def _cast_all(self) -> np.ndarray:
        """Every car's scan of this step, cast at the first scan asked for."""
        if self._scans is None:
            poses = [backend.base_link() for backend in self.cars]
            if self._corners is None:  # the caster makes the boxes in its call
                self._scans = self.cars[0].rays.cast_many(poses, body=self._body[:3])
            else:
                self._scans = self.cars[0].rays.cast_many(poses, self._corners)
        return self._scans

    def state(self, car: int) -> CarState:
        return self.cars[car].state

    def contacts(self, car: int) -> list[Contact]:
        return self._contact_lists()[car]

    def contact_records(self) -> list[list[dict]]:
        return [[c.as_dict() for c in hits] for hits in self._contact_lists()]

    def _contact_lists(self) -> list[list[Contact]]:
        """Every car's contacts of the last step: its wall contact first, then the cars."""
        found = [[Contact("wall")] if car.collision else [] for car in self.cars]
        if self._touching:  # most steps none: no lists built from the codes
            by_car = contacts_from_codes(self._codes, self._touching)
            for hits, cars in zip(found, by_car, strict=True):
                hits += cars
        return found

    def wall_contact(self, car: int) -> bool:
        return self.cars[car].collision

    def at_fault(self, car: int) -> bool:
        return self._faults[car]

    def faults(self) -> list[bool]:
        return list(self._faults)

    def set_vehicle(self, car: int, vehicle) -> None:
        self.cars[car].set_vehicle(vehicle)

    def _find_contacts(self, states: list[CarState]) -> None:
        """The car-car contacts at these states (the Contact lists are built when asked for);
        the footprints, where the test made them (else the scans make their own)."""
        self._scans = None  # the cars moved
        self._corners, self._touching = None, 0
        self._faults = self._none
        if self._all_apart(states):
            return
        motion = np.array([(s.x, s.y, s.yaw, s.speed) for s in states])
        self._corners, self._codes, self._touching = fleet_contacts(
            motion, *self._body, self.fault_speed
        )
        if self._touching:
            self._faults = (self._codes == AT_FAULT).any(axis=1).tolist()

    def _all_apart(self, states: list[CarState]) -> bool:
        """Whether no two cars come near enough to touch (a few cars: in Python, cheaper than
        a compiled call; more: the compiled test decides)."""
        if self.count > PAIR_TEST_CARS:
            return False
        far = self._apart
        for i, a in enumerate(states):
            for b in states[i + 1 :]:
                if math.hypot(a.x - b.x, a.y - b.y) <= far:
                    return False
        return True

    @property
    def corners(self) -> np.ndarray:
        """(cars, 4, 2): the cars' footprints now."""
        if self._corners is None:
            poses = np.array([backend.base_link() for backend in self.cars])
            self._corners = footprint_corners(self.footprint, poses)
        return self._corners
