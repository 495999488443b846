"""Racing against opponents as a Gymnasium env: the learner drives car 0 of the multi-car env,
the drivers of race.opponents (conf/race/default.yaml) the others.

`make_env` and the trainer build it in RaceEnv's place when race.opponents is non-empty, so a
learner trains against opponents unchanged: the same spaces, rewards and info keys as
RaceEnv's (car 0's, plus the race's `position` and `contacts`), the episode car 0's. The
opponents act on their own observations (and pose, for a path follower) every step; one whose
race ended stands where it stopped. Seeds: the reset's seed seeds the multi-car env (car k
gets seed + k) and opponent k its own draws with seed + k.
"""

from __future__ import annotations

import gymnasium as gym

from f1exp.envs.multi_car import MultiCarEnv

LEARNER = "car_0"


class OpponentsEnv(gym.Env):
    """Car 0 of `race` driven by the caller; car k >= 1 by `opponents[k - 1]` (Policy objects:
    act(obs), reset(), seed(seed), uses_pose)."""

    def __init__(self, race: MultiCarEnv, opponents: list) -> None:
        if len(opponents) != len(race.possible_agents) - 1:
            raise ValueError(
                f"{len(opponents)} opponents for {len(race.possible_agents) - 1} other cars"
            )
        self.race, self.opponents = race, list(opponents)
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
        return self.learner.render()

    def close(self) -> None:
        self.race.close()


def build_opponents_env(cfg, render_mode: str | None = None) -> OpponentsEnv:
    """The env of car 0 against race.opponents' drivers (built by race.opponent_drivers)."""
    from hydra.utils import instantiate
    from omegaconf import OmegaConf

    from f1exp.envs.multi_car import build_parallel_env

    nodes = list(cfg.race.opponents)
    one = OmegaConf.create(OmegaConf.to_container(cfg, resolve=False))
    one.race.cars = 1 + len(nodes)
    race = build_parallel_env(one, render_mode=render_mode)
    build = instantiate(cfg.race.opponent_drivers)
    opponents = build(cfg=one, nodes=nodes, key="race.opponents",
                      observation_space=race.observation_space(LEARNER))  # fmt: skip
    return OpponentsEnv(race, opponents)
