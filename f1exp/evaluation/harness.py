"""Evaluation as configured: the env's episode rules replaced by cfg.eval's, the configured
driver, cfg.eval.episodes episodes in one env or cfg.eval.num_envs side by side."""

from __future__ import annotations

import math

from omegaconf import DictConfig, OmegaConf

from f1exp.agents.build import build_policy
from f1exp.envs.factory import build_env, build_track
from f1exp.envs.vector import make_vector_env
from f1exp.evaluation.episodes import episode_seed, run_episode, run_vector_episodes
from f1exp.evaluation.record import EpisodeResult
from f1exp.evaluation.video import recorded


def evaluation_config(cfg: DictConfig) -> DictConfig:
    """The run's config with the env's episode rules replaced by the evaluation rules (cfg.eval)."""
    cfg = OmegaConf.create(OmegaConf.to_container(cfg, resolve=True))
    cfg.env.start.mode = cfg.eval.start.mode
    cfg.env.start.s = cfg.eval.start.s
    cfg.env.start.lateral = cfg.eval.start.lateral
    cfg.env.start.speed = 0.0
    cfg.env.max_laps = cfg.eval.laps
    cfg.env.time_limit = cfg.eval.time_limit
    cfg.env.min_mean_speed = cfg.eval.min_mean_speed
    cfg.env.terminate_on_collision = True
    return cfg


def run_episodes(cfg: DictConfig, device: str = "cpu") -> tuple[object, list[EpisodeResult]]:
    """(track, results) of cfg.eval.episodes episodes of cfg.agent's policy under the rules
    of `cfg` (pass it through `evaluation_config` first for cfg.eval's rules)."""
    count, num_envs = int(cfg.eval.episodes), int(cfg.eval.num_envs)
    if num_envs < 1:
        raise ValueError(f"eval.num_envs must be >= 1, got {num_envs}")
    if num_envs == 1:
        env = build_env(cfg, render_mode="rgb_array" if cfg.eval.video else None)
        policy = build_policy(cfg, env.observation_space, device)
        driven = recorded(env, cfg.eval)  # with eval.video, every episode's MP4 and GIF
        try:
            episodes = [
                run_episode(driven, policy, seed=episode_seed(cfg.seed, k)) for k in range(count)
            ]
        finally:
            driven.close()
        return env.track, episodes
    if cfg.eval.video:
        raise ValueError("eval.video=true draws from one env in this process: set eval.num_envs=1")
    if cfg.env.new_track_each_episode:
        raise ValueError(
            "eval.num_envs > 1 needs one track for all episodes: "
            "set env.new_track_each_episode=false"
        )
    envs = make_vector_env(cfg, num_envs, str(cfg.eval.workers))
    policies = [build_policy(cfg, envs.single_observation_space, device) for _ in range(num_envs)]
    per_env = math.ceil(count / num_envs)
    try:
        got = run_vector_episodes(envs, policies, per_env, seed=int(cfg.seed))
    finally:
        envs.close()
    # episode k is env k % num_envs's (k // num_envs)-th, seeded as in the sequential run
    episodes = [got[k % num_envs][k // num_envs] for k in range(count)]
    return build_track(cfg.track), episodes
