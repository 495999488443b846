"""Several cars on one track in one simulator: the interface both backends' multi-car versions
implement, a one-car view of it that RaceEnv's code can drive, and building one from config.

A fleet steps every car at once (`step(commands)`, one (steer, speed) target pair per car, in
car order); per car it gives the state, the scan (walls and the other cars' bodies) and the
contacts of the last step or reset (f1exp.sim.cars.Contact: cause `wall` or `car`, the other
car, the fault). What a contact does to the race is the env's rule (conf/race/default.yaml);
what it does to the cars is the backend's physics: in sim=mujoco the bodies collide, in
sim=single_track (no contact forces) a car stops at a wall, and a car at fault in a car-car
contact is put back where it started the step, at rest.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence

import numpy as np

from f1exp.sim.base import CarState, SimBackend
from f1exp.sim.cars import Contact


class Fleet(ABC):
    """N cars on one track. `count` cars, `control_dt` seconds per step."""

    count: int
    control_dt: float

    @abstractmethod
    def reset(self, poses: Sequence, speeds: Sequence[float] | None = None) -> list[CarState]:
        """Place car i's base_link exactly at poses[i] [x, y, yaw] (at speeds[i], else at rest)."""

    @abstractmethod
    def step(self, commands: Sequence[tuple[float, float]]) -> list[CarState]:
        """Advance one control period, car i holding its targets commands[i] = (steer, speed)."""

    @abstractmethod
    def scan(self, car: int) -> np.ndarray:
        """Car i's exact LiDAR ranges (m): the walls and the other cars' bodies."""

    def scans(self, cars: Sequence[int]) -> np.ndarray:
        """(len(cars), beams): the exact scans of these cars (ascending car numbers), to read
        only: a fleet that casts every car at once may hand out its own array."""
        return np.stack([self.scan(i) for i in cars])

    @abstractmethod
    def state(self, car: int) -> CarState:
        """Car i's current state."""

    @abstractmethod
    def contacts(self, car: int) -> list[Contact]:
        """Car i's contacts during the last step (or at the reset)."""

    def contact_records(self) -> list[list[dict]]:
        """Per car, its contacts of the last step as dicts (Contact.as_dict: the env's info)."""
        return [[c.as_dict() for c in self.contacts(k)] for k in range(self.count)]

    # The two questions the env asks of every car every step (most steps: no contact at all);
    # a fleet that keeps its contacts may answer them without building the list.
    def wall_contact(self, car: int) -> bool:
        """Whether car i touched a wall during the last step (RaceEnv's collision)."""
        return any(c.cause == "wall" for c in self.contacts(car))

    def at_fault(self, car: int) -> bool:
        """Whether car i caused a car-car contact during the last step (the race's rule)."""
        return any(c.cause == "car" and c.at_fault for c in self.contacts(car))

    def faults(self) -> list[bool]:
        """Per car, at_fault(car): the race's rule asks it of every car every step."""
        return [self.at_fault(k) for k in range(self.count)]

    def set_vehicle(self, car: int, vehicle) -> None:
        """Car i drives a car with these VehicleParams from now on (domain randomisation)."""
        raise ValueError(
            f"{type(self).__name__} cannot change one car's physics: use randomize=none, or "
            "randomise only lidar_* and latency_steps"
        )

    def close(self) -> None:  # noqa: B027 - fleets without resources need not override it
        """Release resources."""

    def car(self, i: int) -> CarView:
        return CarView(self, i)


class CarView(SimBackend):
    """Car i of a fleet as a SimBackend, for the per-car RaceEnv of the multi-car env: state,
    scan and wall contact are the fleet's; reset and step move all cars together, so they are
    the fleet's alone (f1exp.envs.multi_car calls them)."""

    def __init__(self, fleet: Fleet, index: int) -> None:
        self.fleet, self.index = fleet, index
        self.control_dt = fleet.control_dt

    def reset(self, pose: np.ndarray, speed: float = 0.0) -> CarState:
        raise RuntimeError("a fleet's cars are reset together: Fleet.reset(poses)")

    def step(self, steer: float, speed: float) -> CarState:
        raise RuntimeError("a fleet's cars step together: Fleet.step(commands)")

    def scan(self) -> np.ndarray:
        return self.fleet.scan(self.index)

    @property
    def state(self) -> CarState:
        return self.fleet.state(self.index)

    @property
    def collision(self) -> bool:
        """A wall contact (RaceEnv's collision); car contacts follow the race's rule."""
        return self.fleet.wall_contact(self.index)

    def set_vehicle(self, vehicle) -> None:
        self.fleet.set_vehicle(self.index, vehicle)


class SoloFleet(Fleet):
    """One SimBackend as a fleet of one: a program serving one car or several (the ROS bridge)
    drives its one car through the backend itself, exactly as make_env's RaceEnv does."""

    def __init__(self, backend: SimBackend) -> None:
        self.backend, self.count, self.control_dt = backend, 1, backend.control_dt

    def reset(self, poses: Sequence, speeds: Sequence[float] | None = None) -> list[CarState]:
        (pose,) = poses
        return [self.backend.reset(np.asarray(pose), 0.0 if speeds is None else speeds[0])]

    def step(self, commands: Sequence[tuple[float, float]]) -> list[CarState]:
        ((steer, speed),) = commands
        return [self.backend.step(steer, speed)]

    def scan(self, car: int) -> np.ndarray:
        return self.backend.scan()

    def state(self, car: int) -> CarState:
        return self.backend.state

    def contacts(self, car: int) -> list[Contact]:
        return [Contact("wall")] if self.backend.collision else []

    def set_vehicle(self, car: int, vehicle) -> None:
        self.backend.set_vehicle(vehicle)

    def close(self) -> None:
        self.backend.close()


# The fleet of each backend that has one, by the backend's `_target_` in conf/sim/.
SINGLE_TRACK = "f1exp.sim.single_track.SingleTrackBackend"
MUJOCO = "f1exp.sim.mujoco_backend.MujocoBackend"


def build_fleet(sim_cfg, *, track, vehicle, lidar, cars: int, fault_speed: float) -> Fleet:
    """The fleet of the configured `sim` (its node of the composed config) with `cars` cars;
    `fault_speed` (race.fault_speed): f1exp.sim.cars."""
    from hydra.utils import instantiate
    from omegaconf import OmegaConf

    if cars < 1:
        raise ValueError(f"race.cars must be >= 1, got {cars}")
    target = str(sim_cfg.get("_target_"))
    if target == SINGLE_TRACK:
        from f1exp.sim.single_track_cars import SingleTrackCars

        first = instantiate(sim_cfg)(track=track, vehicle=vehicle, lidar=lidar)
        return SingleTrackCars(first, cars, fault_speed)
    if target == MUJOCO:
        node = OmegaConf.merge(sim_cfg, {"_target_": "f1exp.sim.mujoco_cars.MujocoCars"})
        return instantiate(node)(
            track=track, vehicle=vehicle, lidar=lidar, cars=cars, fault_speed=fault_speed
        )
    raise ValueError(
        f"sim {target} has no multi-car version: the multi-car env needs sim=single_track or "
        "sim=mujoco (conf/sim/)"
    )
