"""The record of one finished episode, and summaries over many.

`episode_record` is the one place an episode's infos become its record: evaluation in one env
or a vector env, periodic evaluation during training and the trainer's episode logs all use it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field

import numpy as np


@dataclass
class EpisodeResult:
    laps: int
    lap_times: list[float]
    collision: bool
    progress: float  # laps driven, fractional (1.0 = one full lap)
    steps: int
    wrong_way: bool = False
    time: float = 0.0  # s of simulated time
    reward: float = 0.0  # sum of the rewards of its steps
    domain: dict = field(default_factory=dict)  # the episode's randomised parameters
    trajectory: np.ndarray = field(default=None, repr=False)  # (steps + 1, 2) positions
    speeds: np.ndarray = field(default=None, repr=False)  # (steps + 1,) m/s

    def to_json(self) -> dict:
        d = asdict(self)
        d.pop("trajectory")
        d.pop("speeds")
        return d


def episode_record(infos: Sequence[Mapping], reward: float = 0.0) -> EpisodeResult:
    """The record of an episode from its infos: the reset's first, then one per step (the
    keys of f1exp.envs.vector.VECTOR_INFO_KEYS, which every env's info holds)."""
    if not infos:
        raise ValueError("episode_record needs at least the reset's info")
    last = infos[-1]
    return EpisodeResult(
        laps=int(last["lap"]),
        lap_times=[float(t) for t in last["lap_times"]],
        collision=bool(last["collision"]),
        progress=float(last["total_progress"]),
        steps=len(infos) - 1,
        wrong_way=bool(last["wrong_way"]),
        time=float(last["time"]),
        reward=float(reward),
        domain=dict(infos[0]["domain"]),
        trajectory=np.asarray([info["pose"][:2] for info in infos]),
        speeds=np.asarray([info["speed"] for info in infos]),
    )


OBJECTIVES = ("progress", "lap_time")


def objective(summary: Mapping, kind: str, time_limit: float) -> float:
    """The figure a sweeper optimises: `progress` (mean laps driven; maximise) or `lap_time`
    (mean lap time, s, and `time_limit` when no lap was completed; minimise)."""
    if kind == "progress":
        return float(summary["mean_progress"])
    if kind == "lap_time":
        lap = summary["mean_lap_time"]
        return float(time_limit) if lap is None else float(lap)
    raise ValueError(f"objective must be one of {OBJECTIVES}, got {kind!r}")


def better(a: Mapping, b: Mapping | None) -> bool:
    """Whether evaluation summary `a` beats `b`: more clean laps, then faster laps, then more
    progress. Laps first, not progress: two runs that finish every lap differ in progress only
    by how far past the line the last step went, which must not outrank a faster lap."""
    if b is None:
        return True
    key = lambda s: (s["mean_laps"], -(s["mean_lap_time"] or float("inf")), s["mean_progress"])  # noqa: E731
    return key(a) > key(b)


def summarize(episodes: Sequence[EpisodeResult]) -> dict:
    """Means over episodes. A collision ends an evaluation episode, so every lap counted in
    `total_laps` was driven without one."""
    lap_times = [t for e in episodes for t in e.lap_times]
    return {
        "episodes": len(episodes),
        "collision_rate": float(np.mean([e.collision for e in episodes])),
        "mean_progress": float(np.mean([e.progress for e in episodes])),
        "mean_laps": float(np.mean([e.laps for e in episodes])),
        "total_laps": int(sum(e.laps for e in episodes)),
        "best_lap_time": min(lap_times) if lap_times else None,
        "mean_lap_time": float(np.mean(lap_times)) if lap_times else None,
    }
