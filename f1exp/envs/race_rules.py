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
    overtake_margin: float = 0.0  # m one car must lead another by, having trailed it, to pass

    def __post_init__(self) -> None:
        if self.cars < 1:
            raise ValueError(f"race.cars must be >= 1, got {self.cars}")
        if self.contact not in CONTACT_RULES:
            raise ValueError(f"race.contact must be one of {CONTACT_RULES}, got {self.contact!r}")
        if self.contact_penalty < 0 or self.fault_speed < 0:
            raise ValueError("race.contact_penalty and race.fault_speed must be >= 0")
        if self.overtake_margin < 0:
            raise ValueError(f"race.overtake_margin must be >= 0 m, got {self.overtake_margin}")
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
            overtake_margin=float(race.overtake_margin),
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
    """Each car's position (1 = leading) from how far it has driven since the start line (laps
    or metres: only the order counts); level cars rank by index."""
    # reverse keeps the sort stable: of two cars level, the lower index ranks first
    order = sorted(range(len(progress)), key=progress.__getitem__, reverse=True)
    position = [0] * len(progress)
    for place, k in enumerate(order, start=1):
        position[k] = place
    return position


def order_matrix(progress) -> list[list[bool]]:
    """ahead[i][j]: car i is ahead of car j (more progress; a tie goes to the lower slot).
    Lists, not an array: `passes` reads and flips single entries every step."""
    p = [float(v) for v in progress]
    return [[p[i] > p[j] or (p[i] == p[j] and i < j) for j in range(len(p))] for i in range(len(p))]


def passes(ahead: list[list[bool]], progress, racing, margin: float) -> list[tuple[int, int]]:
    """The overtakes (by, on) since `ahead` was last updated, which it is: between two cars both
    racing, the one behind leading by more than `margin` (progress' unit). The margin keeps two
    cars side by side, whose centreline projections swap back and forth, from counting as many
    passes; a car out of the race is passed for nothing."""
    made = []
    for i in range(len(progress)):
        for j in range(len(progress)):
            if i == j or not (ahead[i][j] and racing[i] and racing[j]):
                continue
            if progress[j] - progress[i] > margin:  # j, behind i, now leads it by the margin
                ahead[i][j], ahead[j][i] = False, True
                made.append((j, i))
    return made


def car_ahead(distance, k: int, racing) -> int | None:
    """The racing car directly ahead of car k in race order (None: k leads)."""
    key = [(d, -j) for j, d in enumerate(distance)]
    rivals = [j for j in range(len(distance)) if j != k and racing[j] and key[j] > key[k]]
    return min(rivals, key=lambda j: key[j]) if rivals else None


class RaceTracker:
    """What each step did to each car's race, from the metres every car has driven since the
    line: the metres it gained on the car directly ahead before the step (that car's, so a
    pass is no jump) and its overtakes made minus suffered. The racing reward terms' input
    (f1exp.envs.rewards.RaceStep)."""

    def __init__(self, cars: int, margin: float) -> None:
        self.cars, self.margin = cars, float(margin)
        self.reset([0.0] * cars)

    def reset(self, distance) -> None:
        self.distance = [float(d) for d in distance]
        self.ahead = order_matrix(self.distance)

    def step(self, distance, racing) -> list[tuple[float, int]]:
        """(m gained on the car ahead, passes made - suffered) per car; `racing`: per car,
        whether it was still in the race at the step."""
        before, now = self.distance, [float(d) for d in distance]
        gained = []
        for k in range(self.cars):
            j = car_ahead(before, k, racing)
            gained.append(0.0 if j is None else float((now[k] - before[k]) - (now[j] - before[j])))
        made = passes(self.ahead, now, racing, self.margin)
        net = [sum(by == k for by, _ in made) - sum(on == k for _, on in made)
               for k in range(self.cars)]  # fmt: skip
        self.distance = now
        return list(zip(gained, net, strict=True))
