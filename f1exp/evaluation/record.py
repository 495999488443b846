"""The record of one finished episode, and summaries over many.

`episode_record` is the one place an episode's infos become its record: evaluation in one env
or a vector env, periodic evaluation during training and the trainer's episode logs all use it.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field

import numpy as np

log = logging.getLogger(__name__)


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
    # why it ended (f1exp.envs.race_env.END_REASONS): laps | collision | wrong_way | time_limit |
    # car_contact, or stopped (cut short by its caller, not ended by the env)
    end_reason: str = "stopped"
    time_limit: float | None = None  # s, the episode's own (env.time_limit=auto: per track)
    seed: int | None = None  # the episode's seed: its env reset and its policy's draws
    trajectory: np.ndarray = field(default=None, repr=False)  # (steps + 1, 2) positions
    speeds: np.ndarray = field(default=None, repr=False)  # (steps + 1,) m/s

    def to_json(self) -> dict:
        d = asdict(self)
        d.pop("trajectory")
        d.pop("speeds")
        return d


def episode_record(
    infos: Sequence[Mapping], reward: float = 0.0, seed: int | None = None
) -> EpisodeResult:
    """The record of an episode from its infos: the reset's first, then one per step (the
    keys of f1exp.envs.vector.VECTOR_INFO_KEYS, which every env's info holds); `seed`, the one
    it was run with."""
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
        end_reason=str(last.get("end_reason") or "stopped"),
        time_limit=None if last.get("time_limit") is None else float(last["time_limit"]),
        seed=None if seed is None else int(seed),
        trajectory=np.asarray([info["pose"][:2] for info in infos]),
        speeds=np.asarray([info["speed"] for info in infos]),
    )


OBJECTIVES = ("progress", "lap_time")


def objective(summary: Mapping, kind: str, time_limit: float | str | None = None) -> float:
    """The figure a sweeper optimises: `progress` (mean laps driven; maximise) or `lap_time`
    (mean lap time, s, and the time limit when no lap was completed; minimise). The time limit
    is `time_limit` in s, else (None or auto) the longest of the episodes' own."""
    if kind == "progress":
        return float(summary["mean_progress"])
    if kind == "lap_time":
        lap = summary["mean_lap_time"]
        if lap is not None:
            return float(lap)
        if time_limit is None or time_limit == "auto":
            time_limit = summary["time_limit"]
        return float("inf") if time_limit is None else float(time_limit)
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
    `total_laps` was driven without one. `time_limited` counts the episodes the clock ended
    (their laps cut short), `time_limit` is the longest episode limit (s). Scalars only: the
    trainer logs the summary as TensorBoard hparams metrics."""
    lap_times = [t for e in episodes for t in e.lap_times]
    limits = [e.time_limit for e in episodes if e.time_limit is not None]
    return {
        "episodes": len(episodes),
        "collision_rate": float(np.mean([e.collision for e in episodes])),
        # episodes a car contact the car caused ended (race.contact=end; a wall crash is not one)
        "car_contact_rate": float(np.mean([e.end_reason == "car_contact" for e in episodes])),
        "mean_progress": float(np.mean([e.progress for e in episodes])),
        "mean_laps": float(np.mean([e.laps for e in episodes])),
        "total_laps": int(sum(e.laps for e in episodes)),
        "best_lap_time": min(lap_times) if lap_times else None,
        "mean_lap_time": float(np.mean(lap_times)) if lap_times else None,
        "time_limited": sum(e.end_reason == "time_limit" for e in episodes),
        "time_limit": max(limits) if limits else None,
    }


def end_reasons(episodes: Sequence[EpisodeResult]) -> dict[str, int]:
    """How many episodes ended for each reason (only the reasons that occurred)."""
    reasons = [e.end_reason for e in episodes]
    return {r: reasons.count(r) for r in sorted(set(reasons))}


def cut_short(episodes: Sequence[EpisodeResult], laps: int) -> list[int]:
    """Indices of the episodes the time limit ended before `laps` laps."""
    return [k for k, e in enumerate(episodes) if e.end_reason == "time_limit" and e.laps < laps]


def warn_cut_short(episodes, laps: int, where: str) -> None:
    """A warning line per episode the time limit ended before its laps: its figures are not
    those of the laps asked for."""
    for k in cut_short(episodes, laps):
        e = episodes[k]
        log.warning(
            "%s episode %d: the time limit (%.1f s) ended it after %d of %d laps: raise "
            "eval.time_limit (or lower eval.min_mean_speed with eval.time_limit=auto)",
            *(where, k, e.time_limit or e.time, e.laps, laps),
        )
