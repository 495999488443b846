"""Head to head: several cars on one track as a PettingZoo ParallelEnv.

Each car (agent `car_0` on pole, `car_1`, ...) is driven through a RaceEnv of its own (the same
action and observation spaces, action scaling, reward terms, lap counting, episode ends, info
keys and domain randomisation as `make_env`'s), whose simulator is that car's view of one
shared fleet (f1exp.sim.fleet): the fleet steps all cars at once, and every car's LiDAR sees the
others' bodies. On top of RaceEnv's rules, the race's (conf/race/default.yaml, RaceRules):

- start: the cars on a staggered grid behind the start line (env.start.s), lap counting from
  the line (a car's first lap includes its run up to it; a car placed by the `poses` option
  starts at its signed distance from the line, within half a lap);
- car-car contact: reported per car in info["contacts"] (each {cause, other, at_fault}; wall
  contacts too); race.contact decides what it does to the car at fault: `end` terminates its
  episode (info["end_reason"] `car_contact`), `penalty` takes race.contact_penalty off its
  reward (info["reward_terms"]["car_contact"]), `none` nothing. Wall contacts end a car's
  episode as RaceEnv's collisions do (env.terminate_on_collision);
- position: info["position"], 1 for the car with the most laps driven from the line;
- the racing reward terms (f1exp.envs.rewards.RaceTerm, reward=race): each car's metres gained
  on the car ahead, overtakes (race.overtake_margin) and contact at fault, paid into its reward
  and info["reward_terms"] after every step;
- a car whose episode ended leaves `agents` and stands where it is (target speed 0), an
  obstacle to the others, until the next reset.

Every racing car's scan is measured and pooled in one compiled call per step
(f1exp.sensors.lidar.ScanBatch: the same numbers and draws as each car's own) where the cars pool
alike. Cars may drive under different observation contracts (`car_envs`: a checkpoint's speed scale,
action envelope or pooling, f1exp.agents.drivers), all on one LiDAR geometry (the fleet casts one
sensor). With env.new_track_each_episode every reset builds a new track (its seed drawn from the
reset's) and a fleet on it.

Reset options: {"poses": [[x, y, yaw], ...]} places the cars exactly there instead of the grid
(others are warned of and ignored: PettingZoo's API test passes some).
Seeds: car k's RaceEnv is seeded seed + k (its LiDAR noise and domain draws).
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
from pettingzoo import ParallelEnv

from f1exp.envs.race_env import RaceEnv
from f1exp.envs.race_rules import RaceRules, RaceTracker, race_order
from f1exp.envs.rewards import ContactPenalty, RaceStep
from f1exp.sensors.lidar import ScanBatch
from f1exp.sim.fleet import Fleet

RESET_OPTIONS = ("poses",)


class MultiCarEnv(ParallelEnv):
    metadata = {"name": "f1exp_race_v0", "render_modes": []}

    def __init__(
        self, seats: list[RaceEnv], fleet: Fleet, rules: RaceRules, new_track=None, new_fleet=None
    ) -> None:
        """`new_track(seed)` and `new_fleet(track)`: a new track and its fleet every reset."""
        self.seats, self.fleet, self.rules = seats, fleet, rules
        self.new_track, self.new_fleet = new_track, new_fleet
        self._tracks = np.random.default_rng()
        self.tracker = RaceTracker(len(seats), rules.overtake_margin)
        # The tracker feeds the racing reward terms alone: a race without them skips it.
        self.pays_race_terms = any(seat.reward.race_terms for seat in seats)
        self.slots = list(range(len(seats)))  # car k starts from grid slot slots[k] (0 = pole)
        self.possible_agents = [f"car_{k}" for k in range(len(seats))]
        self.agents: list[str] = []
        self.render_mode = None
        self.track = seats[0].track
        self._index = {agent: k for k, agent in enumerate(self.possible_agents)}
        # Cars that pool their scans alike have them measured and pooled in one call per step.
        pooling = {(seat.contract.scan.downsample, seat.contract.scan.max_range) for seat in seats}
        self._pooling = pooling.pop() if len(pooling) == 1 else None
        self._batches: dict[tuple, ScanBatch] = {}  # by the cars racing; emptied at reset

    def observation_space(self, agent: str):
        return self.seats[self._index[agent]].observation_space

    def action_space(self, agent: str):
        return self.seats[self._index[agent]].action_space

    def reset(self, seed: int | None = None, options: dict | None = None):
        if self.new_track is not None:
            self._use_new_track(seed)
        line = self._start_line(seed)
        poses = self._start_poses(options, line)
        starts = [
            seat._start(None if seed is None else seed + k, {"pose": pose})
            for k, (seat, pose) in enumerate(zip(self.seats, poses, strict=True))
        ]
        states = self.fleet.reset([p for p, _ in starts], [v for _, v in starts])
        self._batches = {}  # the episode's sensors
        self.agents = list(self.possible_agents)
        observations, infos = {}, {}
        half = 0.5 * self.track.length
        for agent, seat, state in zip(self.agents, self.seats, states, strict=True):
            observations[agent], _ = seat._started(state)
            # Laps count from the line: a car starts the distance it stands from it (signed,
            # within half a lap), a grid slot's distance behind it.
            distance = (seat.laps.s - line + half) % self.track.length - half
            seat.laps.reset(seat.laps.s, seat.t, distance=distance)
            infos[agent] = seat._info(state, seat._last_scan, collision=False)
        self.tracker.reset([seat.laps.distance for seat in self.seats])
        self._add_race_info(infos)
        return observations, infos

    def step(self, actions: dict[str, Any]):
        agents, index, seats = self.agents, self._index, self.seats
        missing = [a for a in agents if a not in actions]
        if missing:
            raise ValueError(f"step needs an action for every car still racing, missing {missing}")
        cars = [index[a] for a in agents]  # the cars racing before the step
        commands = [(0.0, 0.0)] * len(seats)  # out of the race: stands where it stopped
        chosen = []
        for agent, k in zip(agents, cars, strict=True):
            action, commands[k] = seats[k]._command(actions[agent])
            chosen.append(action)
        states = self.fleet.step(commands)
        scans, lidars = self._measure(cars)
        faults = self.fleet.faults()
        rule = self.rules.contact
        observations, rewards, terminations, truncations, infos = {}, {}, {}, {}, {}
        for n, (agent, k) in enumerate(zip(agents, cars, strict=True)):
            seat = seats[k]
            obs, reward, end, cut, info = seat._stepped(states[k], chosen[n], scans[n], lidars[n])
            if faults[k]:
                if rule == "end":
                    if not end:  # a wall crash or wrong way at the same step keeps its reason
                        info["end_reason"] = "car_contact"
                    end, cut = True, False
                elif rule == "penalty":
                    reward -= self.rules.contact_penalty
                    info["reward_terms"]["car_contact"] = -self.rules.contact_penalty
            observations[agent], rewards[agent], infos[agent] = obs, reward, info
            terminations[agent], truncations[agent] = end, cut
        if self.pays_race_terms:
            racing = [False] * len(seats)
            for k in cars:
                racing[k] = True
            self._pay_race_terms(racing, faults, rewards, infos)
        self._add_race_info(infos)
        self.agents = [a for a in agents if not (terminations[a] or truncations[a])]
        return observations, rewards, terminations, truncations, infos

    def render(self):
        return None

    def close(self) -> None:
        self.fleet.close()

    # -- helpers -------------------------------------------------------------------------------

    def _measure(self, cars: list[int]) -> tuple[list, list]:
        """These cars' measured scans and pooled `lidar` observations, in one compiled call
        when they pool alike; else (None, ...) each, and every car measures its own."""
        if self._pooling is None or not cars:
            return [None] * len(cars), [None] * len(cars)
        key = tuple(cars)
        batch = self._batches.get(key)
        if batch is None:  # the sensors are the episode's (reset): one batch per set of cars
            batch = ScanBatch([self.seats[k].sensor for k in cars], *self._pooling)
            self._batches[key] = batch
        return batch.measure(self.fleet.scans(cars), [self.seats[k].np_random for k in cars])

    def _start_line(self, seed: int | None) -> float:
        """The start line's s: env.start.s, or drawn along the track (env.start.mode=random)."""
        rules = self.seats[0].rules
        if rules.start_mode == "random":
            return float(np.random.default_rng(seed).uniform(0.0, self.track.length))
        return rules.start_s

    def _start_poses(self, options: dict | None, line: float) -> list[np.ndarray]:
        options = {} if options is None else dict(options)
        unknown = sorted(set(options) - set(RESET_OPTIONS))
        if unknown:  # PettingZoo's API test passes some: a warning, not an error
            warnings.warn(
                f"ignoring unknown reset option(s) {unknown}: the one option is 'poses' "
                "([[x, y, yaw], ...])",
                stacklevel=3,
            )
        if "poses" not in options:
            grid = self.rules.grid(self.track, line)
            return [grid[slot] for slot in self.slots]
        poses = [np.asarray(p, dtype=np.float64) for p in options["poses"]]
        if len(poses) != len(self.seats):
            raise ValueError(f"reset option 'poses' needs {len(self.seats)} poses (race.cars)")
        return poses

    def _use_new_track(self, seed: int | None) -> None:
        """A new track (seeded from the reset's seed, else the next draw) and a fleet on it."""
        if seed is not None:
            self._tracks = np.random.default_rng(seed)
        self.track = self.new_track(int(self._tracks.integers(2**31)))
        self.fleet.close()
        self.fleet = self.new_fleet(self.track)
        for k, seat in enumerate(self.seats):
            seat.sim_factory = lambda _track, k=k: self.fleet.car(k)
            seat._use_track(self.track)

    def _pay_race_terms(self, racing: list[bool], faults: list[bool], rewards, infos) -> None:
        """Each stepped car's racing reward terms; `faults`: per car, a car contact at fault."""
        steps = self.tracker.step([seat.laps.distance for seat in self.seats], racing)
        for agent in self.agents:
            k = self._index[agent]
            gained, net = steps[k]
            step = RaceStep(gained, net, faults[k], self.track.length)
            total, parts = self.seats[k].reward.race(step)
            rewards[agent] += total
            infos[agent]["reward_terms"].update(parts)

    def _add_race_info(self, infos: dict[str, dict]) -> None:
        # laps driven from the line: distance / length, ranked by the distance itself
        positions = race_order([seat.laps.distance for seat in self.seats])
        records = self.fleet.contact_records()
        for agent, info in infos.items():
            k = self._index[agent]
            info["position"], info["contacts"] = positions[k], records[k]


# The sensor geometry the fleet casts for every car: its cars may differ in all else a contract
# holds (pooling, speed scale, action envelope), not in these.
SHARED_LIDAR = ("beams", "fov", "max_range", "min_range", "offset")


def check_shared_lidar(car_envs: list) -> None:
    """Refuse cars whose env.lidar geometry differs from car 0's (the fleet casts one LiDAR)."""
    first = car_envs[0].lidar
    for k, env in enumerate(car_envs[1:], start=1):
        for key in SHARED_LIDAR:
            if env.lidar[key] != first[key]:
                raise ValueError(
                    f"car {k} needs env.lidar.{key}={env.lidar[key]}, car 0 has {first[key]}: "
                    "the cars of a race share one LiDAR geometry (the fleet casts one sensor)"
                )


def build_parallel_env(cfg, render_mode: str | None = None, car_envs=None) -> MultiCarEnv:
    """The multi-car env from the composed config (the one make_env composes); `render_mode`:
    each car's RaceEnv's (its render() draws that car); `car_envs`: car k's env node (its
    observation contract), else cfg.env for every car."""
    from functools import partial

    from f1exp.envs.factory import build_track, race_env_kwargs
    from f1exp.sim.fleet import build_fleet

    rules = RaceRules.from_config(cfg.race)
    car_envs = [cfg.env] * rules.cars if car_envs is None else list(car_envs)
    if len(car_envs) != rules.cars:
        raise ValueError(f"{len(car_envs)} car env nodes for race.cars={rules.cars}")
    check_shared_lidar(car_envs)
    track = build_track(cfg.track)
    kwargs = []
    for env in car_envs:
        car = cfg.copy()
        car.env = env
        kwargs.append(race_env_kwargs(car, render_mode, track=track))
    first = kwargs[0]
    if rules.contact == "penalty" and any(
        isinstance(term, ContactPenalty) for term in first["reward"].terms.values()
    ):
        raise ValueError(
            "race.contact=penalty and the reward's ContactPenalty term would both charge a "
            "contact at fault: set race.contact=none (the reward prices it) or turn the term "
            "off (reward.terms.contact=null)"
        )
    new_fleet = partial(build_fleet, cfg.sim, vehicle=first["vehicle"], lidar=first["lidar"],
                        cars=rules.cars, fault_speed=rules.fault_speed)  # fmt: skip
    fleet = new_fleet(track=track)
    seats = []
    for k, kw in enumerate(kwargs):
        kw.pop("sim_factory")
        kw["track_factory"] = None  # the cars share a track: the race builds it (new_track)
        seats.append(RaceEnv(sim_factory=lambda _track, k=k: fleet.car(k), **kw))
    if not cfg.env.new_track_each_episode:
        return MultiCarEnv(seats, fleet, rules)
    return MultiCarEnv(seats, fleet, rules, new_track=partial(build_track, cfg.track),
                       new_fleet=lambda t: new_fleet(track=t))  # fmt: skip


def make_parallel_env(*overrides: str, **choices) -> MultiCarEnv:
    """The trainer's config, composed, as a multi-car PettingZoo ParallelEnv (race.cars cars,
    two by default): `f1exp.make_parallel_env("sim=single_track", "race.cars=3")`. Keyword
    arguments choose config groups, as for make_env."""
    from f1exp.config import compose

    groups = [f"{group}={option}" for group, option in choices.items()]
    return build_parallel_env(compose([*groups, *overrides]))
