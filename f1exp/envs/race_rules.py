"""The rules of a head-to-head race (conf/race/default.yaml): cars, grid, what contact does."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

CONTACT_RULES = ("end", "penalty", "none")


@dataclass(frozen=True)
class RaceRules:
    cars: int
    contact: str  # end | penalty | none: what a car-car contact does to the car at fault
    contact_penalty: float  # reward off per step of contact at fault (contact=penalty)
    fault_speed: float  # m/s towards the other car above which a car is at fault
    grid_behind: float  # m from the start line back to the pole slot
    grid_spacing: float  # m along the centerline between slots
    grid_stagger: float  # m left (even slots) or right (odd slots) of the centerline

    def __post_init__(self) -> None:
        if self.cars < 1:
            raise ValueError(f"race.cars must be >= 1, got {self.cars}")
        if self.contact not in CONTACT_RULES:
            raise ValueError(f"race.contact must be one of {CONTACT_RULES}, got {self.contact!r}")
        if self.contact_penalty < 0 or self.fault_speed < 0:
            raise ValueError("race.contact_penalty and race.fault_speed must be >= 0")
        if self.grid_behind < 0 or self.grid_spacing <= 0:
            raise ValueError(
                f"need race.grid.behind >= 0 and race.grid.spacing > 0 m, got "
                f"{self.grid_behind}, {self.grid_spacing}"
            )

    @classmethod
    def from_config(cls, race) -> RaceRules:
        return cls(
            cars=int(race.cars),
            contact=str(race.contact),
            contact_penalty=float(race.contact_penalty),
            fault_speed=float(race.fault_speed),
            grid_behind=float(race.grid.behind),
            grid_spacing=float(race.grid.spacing),
            grid_stagger=float(race.grid.stagger),
        )

    def slot_behind(self, k: int) -> float:
        """Metres from the start line back to grid slot k's base_link."""
        return self.grid_behind + k * self.grid_spacing

    def grid(self, track, line_s: float) -> list[np.ndarray]:
        """Base_link poses [x, y, yaw] of the grid slots, pole first, facing the race's way."""
        poses = []
        for k in range(self.cars):
            lateral = self.grid_stagger if k % 2 == 0 else -self.grid_stagger
            s = (line_s - self.slot_behind(k)) % track.length
            pose = np.asarray(track.pose_at(s, lateral), dtype=np.float64)
            if not bool(track.contains(pose[:2])):
                raise ValueError(
                    f"grid slot {k} ({self.slot_behind(k)} m behind the line, {lateral} m "
                    f"across) is off the road of track {track.name!r}: shorten race.grid.spacing "
                    "or race.grid.stagger, or race with fewer race.cars"
                )
            poses.append(pose)
        return poses


def race_order(progress: list[float]) -> list[int]:
    """Each car's position (1 = leading) from its laps driven since the start line."""
    order = sorted(range(len(progress)), key=lambda k: (-progress[k], k))
    position = [0] * len(progress)
    for place, k in enumerate(order, start=1):
        position[k] = place
    return position
