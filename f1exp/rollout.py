"""Evaluation episodes: drive a policy in an env and record what a race engineer wants to know."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np
from omegaconf import DictConfig, OmegaConf

from f1exp.agents.policy import Policy


@dataclass
class EpisodeResult:
    laps: int
    lap_times: list[float]
    collision: bool
    progress: float  # laps driven, fractional (1.0 = one full lap)
    steps: int
    wrong_way: bool = False
    time: float = 0.0  # s of simulated time
    trajectory: np.ndarray = field(default=None, repr=False)  # (steps + 1, 2) positions
    speeds: np.ndarray = field(default=None, repr=False)  # (steps + 1,) m/s

    def to_json(self) -> dict:
        d = asdict(self)
        d.pop("trajectory")
        d.pop("speeds")
        return d


def evaluation_config(cfg: DictConfig) -> DictConfig:
    """The run's config with the env's episode rules replaced by the evaluation rules (cfg.eval)."""
    cfg = OmegaConf.create(OmegaConf.to_container(cfg, resolve=True))
    cfg.env.start.mode = cfg.eval.start.mode
    cfg.env.start.s = cfg.eval.start.s
    cfg.env.start.lateral = cfg.eval.start.lateral
    cfg.env.start.speed = 0.0
    cfg.env.max_laps = cfg.eval.laps
    cfg.env.time_limit = cfg.eval.time_limit
    cfg.env.terminate_on_collision = True
    return cfg


def run_episode(env, policy: Policy, seed: int | None = None) -> EpisodeResult:
    obs, info = env.reset(seed=seed)
    policy.reset()
    positions, speeds = [info["pose"][:2]], [info["speed"]]
    steps, terminated, truncated = 0, False, False
    while not (terminated or truncated):
        obs, _, terminated, truncated, info = env.step(policy.act(obs))
        positions.append(info["pose"][:2])
        speeds.append(info["speed"])
        steps += 1
    return EpisodeResult(
        laps=int(info["lap"]),
        lap_times=[float(t) for t in info["lap_times"]],
        collision=bool(info["collision"]),
        progress=float(info["total_progress"]),
        steps=steps,
        wrong_way=bool(info["wrong_way"]),
        time=float(info["time"]),
        trajectory=np.asarray(positions),
        speeds=np.asarray(speeds),
    )


def summarize(episodes: list[EpisodeResult]) -> dict:
    lap_times = [t for e in episodes for t in e.lap_times]
    return {
        "episodes": len(episodes),
        "collision_rate": float(np.mean([e.collision for e in episodes])),
        "mean_progress": float(np.mean([e.progress for e in episodes])),
        "mean_laps": float(np.mean([e.laps for e in episodes])),
        "best_lap_time": min(lap_times) if lap_times else None,
        "mean_lap_time": float(np.mean(lap_times)) if lap_times else None,
    }
