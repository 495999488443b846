"""The circuit leaderboard: one driver on a set of real circuits, each evaluated as f1exp-eval
evaluates (evaluation_config, run_episodes), one row per circuit against its raceline's lap time.

Circuits run one after another, or `leaderboard.workers` side by side in spawned worker
processes (each with its own env and policy); the rows are the same either way.
"""

from __future__ import annotations

import statistics
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from multiprocessing import get_context

import numpy as np
from omegaconf import DictConfig, ListConfig, OmegaConf

from f1exp.evaluation.harness import evaluation_config, run_episodes
from f1exp.evaluation.record import EpisodeResult
from f1exp.tracks.circuits import circuit_names, circuit_path


@dataclass
class CircuitRow:
    """One circuit's evaluation: its episodes and what the table says of them."""

    name: str
    length: float  # m, centerline
    raceline_time: float | None  # s, the raceline's lap time (None: no raceline)
    laps_wanted: int  # eval.laps x episodes
    episodes: list[EpisodeResult] = field(repr=False)
    track: object = field(default=None, repr=False)  # for the pictures (this process only)

    @property
    def clean_laps(self) -> int:
        """Laps completed; a collision ends an evaluation episode, so each was clean."""
        return sum(e.laps for e in self.episodes)

    @property
    def collisions(self) -> int:
        return sum(e.collision for e in self.episodes)

    @property
    def clean(self) -> bool:
        return self.clean_laps == self.laps_wanted and self.collisions == 0

    @property
    def lap_time(self) -> float | None:
        """The fastest lap, s (from the standing start, the second lap is a flying one)."""
        times = [t for e in self.episodes for t in e.lap_times]
        return min(times) if times else None

    @property
    def ratio(self) -> float | None:
        """Fastest lap / the raceline's lap time."""
        if self.lap_time is None or self.raceline_time is None:
            return None
        return self.lap_time / self.raceline_time

    @property
    def progress(self) -> float:
        """Mean laps driven per episode (fractional)."""
        return float(np.mean([e.progress for e in self.episodes]))


def chosen_circuits(cfg: DictConfig) -> list[str]:
    """leaderboard.circuits: `all` (every circuit of track.folder) or a list of names."""
    choice = cfg.leaderboard.circuits
    names = circuit_names(cfg.track.folder)
    if isinstance(choice, str):
        if choice != "all":
            raise ValueError(
                f"leaderboard.circuits must be 'all' or a list of names, got {choice!r}"
            )
        return names
    if not isinstance(choice, ListConfig | list) or not choice:
        raise ValueError(f"leaderboard.circuits must be 'all' or a list of names, got {choice}")
    return [str(name) for name in choice]


def name_circuit(track_cfg: DictConfig, name: str) -> None:
    """Point a track=circuit node at circuit `name` (its path too: a resolved config no longer
    derives it from the name)."""
    track_cfg.name = name
    track_cfg.path = str(circuit_path(name, track_cfg.folder))


def evaluate_circuit(cfg: DictConfig | dict, name: str, device: str) -> CircuitRow:
    """The row of circuit `name` under the config's driver and evaluation rules."""
    cfg = OmegaConf.create(cfg) if isinstance(cfg, dict) else cfg.copy()
    name_circuit(cfg.track, name)
    cfg = evaluation_config(cfg)
    track, episodes = run_episodes(cfg, device)
    line = getattr(track, "raceline", None)
    return CircuitRow(
        name=track.name,
        length=track.length,
        raceline_time=None if line is None else line.lap_time,
        laps_wanted=int(cfg.eval.laps) * int(cfg.eval.episodes),
        episodes=episodes,
        track=track,
    )


def _worker_row(cfg: dict, name: str, device: str) -> CircuitRow:
    row = evaluate_circuit(cfg, name, device)
    row.track = None  # rebuilt in the parent for the pictures: tracks need not travel
    return row


def run_leaderboard(
    cfg: DictConfig, device: str = "cpu", on_row: Callable[[list[CircuitRow]], None] | None = None
) -> list[CircuitRow]:
    """One row per circuit of leaderboard.circuits, in that order; `on_row(rows so far)` after
    each (so that a long run stopped early leaves the rows it has)."""
    names = chosen_circuits(cfg)
    workers = int(cfg.leaderboard.workers)
    if workers < 1:
        raise ValueError(f"leaderboard.workers must be >= 1, got {workers}")
    rows: list[CircuitRow] = []
    if workers == 1:
        for name in names:
            rows.append(evaluate_circuit(cfg, name, device))
            if on_row is not None:
                on_row(rows)
        return rows
    # Each circuit's config resolved here, after naming it: what refers to the track (a
    # map-following policy's `track: ${track}`) follows it.
    plain = []
    for name in names:
        one = cfg.copy()
        name_circuit(one.track, name)
        plain.append(OmegaConf.to_container(one, resolve=True))
    from hydra.utils import instantiate

    with ProcessPoolExecutor(workers, mp_context=get_context("spawn")) as pool:
        done = pool.map(_worker_row, plain, names, [device] * len(names))
        for row, one in zip(done, plain, strict=True):
            row.track = instantiate(OmegaConf.create(one["track"]))
            rows.append(row)
            if on_row is not None:
                on_row(rows)
    return rows


def totals(rows: list[CircuitRow]) -> dict:
    """The table's last line: clean circuits, clean laps, median ratio, collisions, progress."""
    ratios = [r.ratio for r in rows if r.ratio is not None]
    return {
        "circuits": len(rows),
        "clean_circuits": sum(r.clean for r in rows),
        "clean_laps": sum(r.clean_laps for r in rows),
        "laps_wanted": sum(r.laps_wanted for r in rows),
        "median_ratio": statistics.median(ratios) if ratios else None,
        "ratio_circuits": len(ratios),
        "collisions": sum(r.collisions for r in rows),
        "mean_progress": float(np.mean([r.progress for r in rows])) if rows else 0.0,
    }
