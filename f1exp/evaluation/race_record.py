"""What a race is, as data: the standings followed step by step, and each car's result.

`Standings` is fed the multi-car env's infos after the reset and after every step:

- position: from total progress (laps driven since the line), every step;
- overtakes: between two cars both still racing (neither finished nor out), a change of
  their order by more than `margin` metres of track; it counts for the car that gained (and
  against the other). The margin keeps two cars side by side, whose centreline projections
  swap back and forth, from counting as many passes. Passing a car that is out or has
  finished is no overtake, nor is lapping one (the order by total progress stays);
- finish: a car's `laps`-th crossing of the line, at the crossing's interpolated time;
- out: a car whose episode the env ended before it finished, with the reason
  (collision: a wall; car_contact: at fault in a car-car contact, race.contact=end;
  wrong_way) and the time it happened;
- contacts: each onset of a contact (a wall, or car j), with its cause and fault, counted
  in the car's own record while it races (a contact lasting several steps counts once); the
  race's car-car contacts (`collisions`) once each, while either car races.

`results()` gives each car's result: finishers first by race time, then the others by
distance driven; a car that has not finished when the race ends is out with `grace` (the
leader's finish + race.grace passed) or `time_limit` (the race's clock ran out).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from f1exp.envs.race_rules import order_matrix, passes

FINISHED = "finished"
OUT_REASONS = ("collision", "car_contact", "wrong_way", "grace", "time_limit")


@dataclass
class CarResult:
    """One car's race."""

    driver: str  # its label
    grid: int  # grid slot, 1 = pole
    position: int  # classified position, 1 = winner
    result: str  # finished, or why not (OUT_REASONS)
    laps: int  # completed laps
    progress: float  # laps driven, fractional
    race_time: float | None  # s from the start to its finish (None: did not finish)
    out_time: float | None  # s from the start to the step that ended its race unfinished
    # (a crash, a contact at fault, wrong way; None: finished, or running at the race's end)
    gap: float | None  # s behind the winner at the line (None: did not finish)
    overtakes: int  # passes it made
    overtaken: int  # passes made on it
    wall_contacts: int
    car_contacts: int
    car_contacts_at_fault: int
    trajectory: np.ndarray = field(default=None, repr=False)  # (steps + 1, 2) positions
    speeds: np.ndarray = field(default=None, repr=False)  # (steps + 1,) m/s

    @property
    def finished(self) -> bool:
        return self.result == FINISHED

    def to_json(self) -> dict:
        d = asdict(self)
        d.pop("trajectory")
        d.pop("speeds")
        return d


@dataclass(frozen=True)
class Overtake:
    time: float  # s
    by: int  # the car that gained (env index)
    on: int  # the car passed


class Standings:
    """The race's order, passes, finishes and contacts, followed from the env's infos."""

    def __init__(self, cars: int, track_length: float, laps: int, margin: float) -> None:
        if laps < 1:
            raise ValueError(f"race.laps must be >= 1, got {laps}")
        if margin < 0:
            raise ValueError(f"race.overtake_margin must be >= 0 m, got {margin}")
        self.cars, self.length, self.laps = cars, float(track_length), int(laps)
        self.margin = float(margin) / self.length  # in laps, as progress is
        self.progress = np.zeros(cars)
        self.lap = [0] * cars
        self.finish: list[float | None] = [None] * cars
        self.out: list[str | None] = [None] * cars
        self.out_time: list[float | None] = [None] * cars
        self.overtakes: list[Overtake] = []
        self.contacts = [{"wall": 0, "car": 0, "car_at_fault": 0} for _ in range(cars)]
        self._touching: list[set] = [set() for _ in range(cars)]
        self.collisions: list[tuple[float, int, int]] = []  # (time, i, j): car-car, once each
        self._pairs: set = set()
        self.paths: list[list] = [[] for _ in range(cars)]
        self.speeds: list[list] = [[] for _ in range(cars)]
        self._ahead = np.zeros((cars, cars), dtype=bool)  # _ahead[i, j]: i ahead of j

    # -- feeding it ------------------------------------------------------------------------

    def start(self, infos: list[dict]) -> None:
        """The reset's infos, car by car: the grid order is the first order."""
        for k, info in enumerate(infos):
            self._record(k, info)
        self._ahead = order_matrix(self.progress)

    def step(self, time: float, infos: dict[int, dict], ended: dict[int, str | None]) -> None:
        """One step: `infos` of the cars the env stepped (by index), `ended` those whose episode
        ended at it, with the env's end reason (its `car_contact`: the race's contact rule)."""
        self._count_collisions(time, infos)
        for k, info in infos.items():
            if self.racing(k):
                self._count_contacts(k, info["contacts"])
            self._record(k, info)
            if self.finish[k] is None and self.out[k] is None and self.lap[k] >= self.laps:
                self.finish[k] = float(sum(info["lap_times"][: self.laps]))
        self._passes(time)
        for k, reason in ended.items():
            if self.finish[k] is None and self.out[k] is None:
                self.out[k] = str(reason)
                self.out_time[k] = float(time)

    def _record(self, k: int, info: dict) -> None:
        self.progress[k] = float(info["total_progress"])
        self.lap[k] = int(info["lap"])
        self.paths[k].append(np.asarray(info["pose"][:2], dtype=np.float64))
        self.speeds[k].append(float(info["speed"]))

    def _count_contacts(self, k: int, contacts: list[dict]) -> None:
        now = {(c["cause"], c["other"]) for c in contacts}
        for c in contacts:
            if (c["cause"], c["other"]) in self._touching[k]:
                continue  # the same contact as the last step's
            if c["cause"] == "wall":
                self.contacts[k]["wall"] += 1
            else:
                self.contacts[k]["car"] += 1
                self.contacts[k]["car_at_fault"] += bool(c["at_fault"])
        self._touching[k] = now

    def _count_collisions(self, time: float, infos: dict[int, dict]) -> None:
        """The race's car-car contacts, each once (both cars see it): the onsets of touching
        pairs of which at least one car races (a finished car driving on into one that races
        counts; two cars out, touching, do not)."""
        now = {
            frozenset((k, c["other"]))
            for k, info in infos.items()
            for c in info["contacts"]
            if c["cause"] == "car"
        }
        for pair in now - self._pairs:
            i, j = sorted(pair)
            if self.racing(i) or self.racing(j):
                self.collisions.append((time, i, j))
        self._pairs = now

    def _passes(self, time: float) -> None:
        racing = [self.racing(k) for k in range(self.cars)]
        for by, on in passes(self._ahead, self.progress, racing, self.margin):
            self.overtakes.append(Overtake(time, by=by, on=on))

    # -- reading it ------------------------------------------------------------------------

    def racing(self, k: int) -> bool:
        return self.finish[k] is None and self.out[k] is None

    @property
    def leader_finish(self) -> float | None:
        """When the first car finished (s), None before."""
        done = [t for t in self.finish if t is not None]
        return min(done) if done else None

    def positions(self) -> list[int]:
        """Each car's position now: finishers by race time, then the rest by distance driven."""
        order = sorted(range(self.cars), key=self._rank)
        position = [0] * self.cars
        for place, k in enumerate(order, start=1):
            position[k] = place
        return position

    def _rank(self, k: int):
        t = self.finish[k]
        return (0, t, k) if t is not None else (1, -self.progress[k], k)

    def results(self, labels: list[str], grid: list[int], ended_by: str) -> list[CarResult]:
        """Each car's result, by env index; `labels[k]`, `grid[k]` (1 = pole) its driver's;
        `ended_by`: grace or time_limit, the reason of a car still running."""
        if ended_by not in ("grace", "time_limit"):
            raise ValueError(f"a race ends by grace or time_limit, not {ended_by!r}")
        positions = self.positions()
        winner = self.leader_finish
        out = []
        for k in range(self.cars):
            t = self.finish[k]
            result = FINISHED if t is not None else (self.out[k] or ended_by)
            out.append(
                CarResult(
                    driver=labels[k],
                    grid=grid[k],
                    position=positions[k],
                    result=result,
                    laps=min(self.lap[k], self.laps) if t is not None else self.lap[k],
                    progress=float(self.progress[k]),
                    race_time=t,
                    out_time=self.out_time[k],
                    gap=None if t is None else t - winner,
                    overtakes=sum(o.by == k for o in self.overtakes),
                    overtaken=sum(o.on == k for o in self.overtakes),
                    wall_contacts=self.contacts[k]["wall"],
                    car_contacts=self.contacts[k]["car"],
                    car_contacts_at_fault=self.contacts[k]["car_at_fault"],
                    trajectory=np.asarray(self.paths[k]),
                    speeds=np.asarray(self.speeds[k]),
                )
            )
        return out
