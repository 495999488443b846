"""Racing against opponents as a Gymnasium env: the learner drives car 0 of the multi-car env,
the drivers of race.opponents (conf/race/default.yaml) the others.

`make_env` and the trainer build it in RaceEnv's place when race.opponents is non-empty, so a
learner trains against opponents unchanged: the same spaces, rewards and info keys as
RaceEnv's (car 0's, plus the race's `position` and `contacts`), the episode car 0's. The
opponents act on their own observations (and pose, for a path follower) every step; one whose
race ended stands where it stopped. Seeds: the reset's seed seeds the multi-car env (car k
gets seed + k) and opponent k its own draws with seed + k. An opponent with a checkpoint
(`{agent: dreamer, checkpoint: ...}`) drives its car under the checkpoint's observation
contract (f1exp.agents.drivers); the learner's car keeps the config's env.

An entry of race.opponents may be a list of driver nodes, a pool: each episode one of them,
drawn from the env's generator (seeded by the reset's seed), drives that car (opponents of
several speeds and kinds over a training run on a two-car grid). A pool's drivers share one
observation contract (their car's). On a new track every episode (env.new_track_each_episode)
each driver is given it (Policy.use_track: a path follower follows the new one).
"""

from __future__ import annotations

import gymnasium as gym
from omegaconf import ListConfig

from f1exp.envs.multi_car import MultiCarEnv
from f1exp.sim.render import car_color

LEARNER = "car_0"
LEARNER_STARTS = ("pole", "back")  # race.learner_start: the learner's grid slot


class OpponentsEnv(gym.Env):
    """Car 0 of `race` driven by the caller; car k >= 1 by `opponents[k - 1]` (Policy objects:
    act(obs), reset(), seed(seed), use_track(track), uses_pose), or by one drawn per episode
    from it when it is a list of them (a pool)."""

    def __init__(self, race: MultiCarEnv, opponents: list) -> None:
        if len(opponents) != len(race.possible_agents) - 1:
            raise ValueError(
                f"{len(opponents)} opponents for {len(race.possible_agents) - 1} other cars"
            )
        self.race = race
        self.pools = [list(o) if isinstance(o, list | tuple) else [o] for o in opponents]
        self.opponents = [pool[0] for pool in self.pools]  # this episode's drivers
        self._track = None  # the track the drivers were last given
        self.learner = race.seats[0]  # car 0's RaceEnv: its track, simulator view, rules
        self.observation_space = race.observation_space(LEARNER)
        self.action_space = race.action_space(LEARNER)
        self.render_mode = self.learner.render_mode
        self.metadata = dict(self.learner.metadata)
        self._obs: dict = {}
        self._infos: dict = {}

    # what evaluation and rendering read off an env (EpisodeVideos, the trajectory pictures)
    @property
    def track(self):
        return self.learner.track

    @property
    def sim(self):
        return self.learner.sim

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self._obs, self._infos = self.race.reset(seed=seed, options=options)
        self.opponents = [pool[int(self.np_random.integers(len(pool)))] for pool in self.pools]
        if self.race.track is not self._track:  # a new track: the drivers follow it
            for opponent in (o for pool in self.pools for o in pool):
                opponent.use_track(self.race.track)
            self._track = self.race.track
        for k, opponent in enumerate(self.opponents, start=1):
            if seed is not None:
                opponent.seed(seed + k)
            opponent.reset()
        return self._obs[LEARNER], self._infos[LEARNER]

    def step(self, action):
        if LEARNER not in self.race.agents:
            raise RuntimeError("car 0's episode has ended: reset the env")
        actions = {LEARNER: action}
        for k, opponent in enumerate(self.opponents, start=1):
            agent = self.race.possible_agents[k]
            if agent in self.race.agents:
                obs = self._obs[agent]
                if opponent.uses_pose:
                    obs = {**obs, "pose": self._infos[agent]["pose"]}
                actions[agent] = opponent.act(obs)
        obs, rewards, terminated, truncated, infos = self.race.step(actions)
        self._obs.update(obs)
        self._infos.update(infos)
        return (
            obs[LEARNER],
            float(rewards[LEARNER]),
            bool(terminated[LEARNER]),
            bool(truncated[LEARNER]),
            infos[LEARNER],
        )

    def render(self):
        """The learner's frame with the opponents in their race colours (car k: car_color(k)),
        those out of the race where they stopped."""
        others = [
            (self.race.fleet.state(k).pose, car_color(k)) for k in range(1, len(self.pools) + 1)
        ]
        return self.learner.render(others=others)

    def close(self) -> None:
        self.race.close()


def build_opponents_env(cfg, render_mode: str | None = None) -> OpponentsEnv:
    """The env of car 0 against race.opponents' drivers (built by race.opponent_drivers)."""
    from hydra.utils import instantiate
    from omegaconf import OmegaConf

    from f1exp.envs.multi_car import build_parallel_env

    # each car's pool of driver nodes (an entry that is one node: a pool of one)
    pools = [list(n) if isinstance(n, ListConfig | list) else [n] for n in cfg.race.opponents]
    one = OmegaConf.create(OmegaConf.to_container(cfg, resolve=False))
    one.race.cars = 1 + len(pools)
    envs = instantiate(cfg.race.opponent_envs)  # each driver's env node (its contract)
    build = instantiate(cfg.race.opponent_drivers)
    car_envs, keys = [one.env], [f"race.opponents[{k}]" for k in range(len(pools))]
    for pool, key in zip(pools, keys, strict=True):
        pool_envs = envs(cfg=one, nodes=pool, key=key)
        if any(env != pool_envs[0] for env in pool_envs):
            raise ValueError(
                f"{key}: a pool's drivers must drive under one observation contract (their "
                "car's): put drivers of other contracts (checkpoints) in pools of their own"
            )
        car_envs.append(pool_envs[0])
    race = build_parallel_env(one, render_mode=render_mode, car_envs=car_envs)
    start = str(cfg.race.learner_start)
    if start not in LEARNER_STARTS:
        raise ValueError(f"race.learner_start must be one of {LEARNER_STARTS}, got {start!r}")
    if start == "back":  # the opponents keep their order ahead of it
        race.slots = [len(pools), *range(len(pools))]
    space = race.observation_space(LEARNER)  # of the drivers under the config's contract
    opponents = [build(cfg=one, nodes=pool, key=key, observation_space=space)
                 for pool, key in zip(pools, keys, strict=True)]  # fmt: skip
    return OpponentsEnv(race, opponents)
