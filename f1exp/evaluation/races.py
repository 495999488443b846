"""One race of race.laps laps on the multi-car env, one driver per car (conf/race/default.yaml).

The env is the multi-car env with the race's rules in place of the episode's (`race_config`):
no lap limit and no clock of its own (the race decides when it ends), a standing start, a wall
contact ends a car's race (env.terminate_on_collision). A car that finishes drives on (a car
stopped just past the line would be a wall for the next one) until the race ends: at the
leader's finish + race.grace seconds, at race.time_limit, or when no car is left running.

Grid (race.grid.order): `listed` (race.drivers' order, the first on pole), `rotate` (race j of
a circuit's seeds shifts it by j: over as many seeds as drivers each starts from each slot), or
`drawn` (a permutation drawn from the race's seed). Seeds: the env is reset with the race's
seed (car k's LiDAR noise: seed + k), the driver in slot k seeded seed + k.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from omegaconf import DictConfig, OmegaConf

from f1exp.agents.policy import Policy, with_pose
from f1exp.evaluation.episodes import start_policy
from f1exp.evaluation.race_record import CarResult, Overtake, Standings

GRID_ORDERS = ("listed", "rotate", "drawn")
AUTO = "auto"


@dataclass(frozen=True)
class RaceSettings:
    """race.laps, race.grace, race.time_limit, race.min_mean_speed, race.overtake_margin,
    race.grid.order."""

    laps: int
    grace: float  # s after the leader's finish that the others may still finish
    time_limit: float | str  # s, or auto: laps x the track's length / min_mean_speed
    min_mean_speed: float  # m/s (time_limit=auto)
    overtake_margin: float  # m (f1exp.evaluation.race_record)
    grid_order: str

    def __post_init__(self) -> None:
        if self.laps < 1:
            raise ValueError(f"race.laps must be >= 1, got {self.laps}")
        if self.grace < 0:
            raise ValueError(f"race.grace must be >= 0 s, got {self.grace}")
        if self.time_limit == AUTO:
            if not self.min_mean_speed > 0:
                raise ValueError(f"race.min_mean_speed must be > 0 m/s, got {self.min_mean_speed}")
        elif isinstance(self.time_limit, str) or not self.time_limit > 0:
            raise ValueError(f"race.time_limit must be > 0 s or 'auto', got {self.time_limit!r}")
        if self.grid_order not in GRID_ORDERS:
            raise ValueError(
                f"race.grid.order must be one of {GRID_ORDERS}, got {self.grid_order!r}"
            )

    @classmethod
    def from_config(cls, race: DictConfig) -> RaceSettings:
        limit = race.time_limit
        return cls(
            laps=int(race.laps),
            grace=float(race.grace),
            time_limit=AUTO if limit == AUTO else float(limit),
            min_mean_speed=float(race.min_mean_speed),
            overtake_margin=float(race.overtake_margin),
            grid_order=str(race.grid.order),
        )

    def limit_for(self, track_length: float) -> float:
        """The race's time limit on a track of this length, s."""
        if self.time_limit == AUTO:
            return self.laps * track_length / self.min_mean_speed
        return float(self.time_limit)


def race_config(cfg: DictConfig, cars: int) -> DictConfig:
    """The config of the race's multi-car env: the race's rules in place of the episode's."""
    cfg = OmegaConf.create(OmegaConf.to_container(cfg, resolve=True))
    cfg.race.cars = cars
    cfg.env.new_track_each_episode = False  # a race is on its track (the drivers' map too)
    cfg.env.start.speed = 0.0
    cfg.env.max_laps = None
    # The race keeps the clock; the env's own must never end a car first.
    cfg.env.time_limit = 1e9
    cfg.env.terminate_on_collision = True
    return cfg


def grid_order(order: str, drivers: int, race_index: int, seed: int) -> list[int]:
    """grid[slot] = the driver (index into race.drivers) starting from that slot, 0 = pole."""
    listed = list(range(drivers))
    if order == "listed":
        return listed
    if order == "rotate":
        shift = race_index % drivers
        return listed[shift:] + listed[:shift]
    if order == "drawn":
        return [int(k) for k in np.random.default_rng(seed).permutation(drivers)]
    raise ValueError(f"race.grid.order must be one of {GRID_ORDERS}, got {order!r}")


@dataclass
class RaceResult:
    """One race: where, which seed, how it ended, and every car's result (in grid order)."""

    circuit: str
    seed: int
    laps: int
    ended_by: str  # grace | time_limit | all_done (every car finished or out)
    time: float  # s of racing
    cars: list[CarResult]
    overtakes: list[Overtake] = field(default_factory=list)
    car_contacts: int = 0  # car-car contacts of the race, each once

    def by_position(self) -> list[CarResult]:
        return sorted(self.cars, key=lambda c: c.position)

    def to_json(self) -> dict:
        return {
            "circuit": self.circuit,
            "seed": self.seed,
            "laps": self.laps,
            "ended_by": self.ended_by,
            "time": self.time,
            "car_contacts": self.car_contacts,
            "cars": [c.to_json() for c in self.cars],
            "overtakes": [
                {"time": o.time, "by": self.cars[o.by].driver, "on": self.cars[o.on].driver}
                for o in self.overtakes
            ],
        }


def run_race(
    env,
    drivers: list[Policy],
    labels: list[str],
    settings: RaceSettings,
    seed: int,
    on_frame=None,
) -> RaceResult:
    """One race: drivers[k] (labelled labels[k]) drives the env's car k (grid slot k);
    `on_frame(env)` after the reset and every step (a video's recorder)."""
    if len(drivers) != len(env.possible_agents):
        raise ValueError(f"{len(drivers)} drivers for {len(env.possible_agents)} cars (race.cars)")
    agents = list(env.possible_agents)
    obs, infos = env.reset(seed=seed)
    for k, driver in enumerate(drivers):
        start_policy(driver, seed + k)
    track = env.track
    standings = Standings(len(agents), track.length, settings.laps, settings.overtake_margin)
    standings.start([infos[a] for a in agents])
    if on_frame is not None:
        on_frame(env)
    limit = settings.limit_for(track.length)
    dt = env.fleet.control_dt
    steps, ended_by = 0, "time_limit"
    while True:
        actions = {
            a: drivers[k].act(with_pose(drivers[k], obs[a], infos[a]["pose"]))
            for k, a in enumerate(agents)
            if a in env.agents
        }
        stepped, _, terminated, truncated, step_infos = env.step(actions)
        steps += 1
        time = steps * dt
        obs.update(stepped)
        infos.update(step_infos)
        ended = {
            agents.index(a): step_infos[a].get("end_reason")
            for a in step_infos
            if terminated[a] or truncated[a]
        }
        standings.step(time, {agents.index(a): i for a, i in step_infos.items()}, ended)
        if on_frame is not None:
            on_frame(env)
        leader = standings.leader_finish
        if leader is not None and time >= leader + settings.grace - 1e-9:
            ended_by = "grace"
            break
        if not any(standings.racing(k) for k in range(len(agents))):
            ended_by = "all_done"
            break
        if time >= limit - 1e-9 or not env.agents:
            ended_by = "time_limit"
            break
    grid = list(range(1, len(agents) + 1))
    cars = standings.results(labels, grid, "time_limit" if ended_by == "time_limit" else "grace")
    return RaceResult(
        circuit=str(track.name),
        seed=int(seed),
        laps=settings.laps,
        ended_by=ended_by,
        time=time,
        cars=cars,
        overtakes=list(standings.overtakes),
        car_contacts=len(standings.collisions),
    )
