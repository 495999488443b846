"""The circuit leaderboard: one driver on a set of real circuits, each evaluated as f1exp-eval
evaluates (evaluation_config, run_episodes), one row per circuit against its raceline's lap time.

Reliability: each circuit is run `leaderboard.seeds` times, run j being an evaluation of
eval.episodes episodes with seed `seed + j x eval.episodes` (so its episodes have seeds of their
own: all runs together are episodes seed, seed + 1, ... of one evaluation). A run is clean when
each of its episodes drove every lap asked for without a collision; the row gives the share of
clean runs and the median and range of the runs' fastest laps.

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
    laps_wanted: int  # eval.laps x episodes (of all runs)
    episodes: list[EpisodeResult] = field(repr=False)  # run after run
    track: object = field(default=None, repr=False)  # for the pictures (this process only)
    seeds: int = 1  # runs (leaderboard.seeds), each len(episodes) / seeds episodes

    def __post_init__(self) -> None:
        if self.seeds < 1 or len(self.episodes) % self.seeds:
            raise ValueError(f"{self.name}: {len(self.episodes)} episodes in {self.seeds} runs")

    @property
    def runs(self) -> list[list[EpisodeResult]]:
        """The episodes of each run (each seed), in order."""
        per = len(self.episodes) // self.seeds
        return [self.episodes[j * per : (j + 1) * per] for j in range(self.seeds)]

    @property
    def laps_per_run(self) -> int:
        return self.laps_wanted // self.seeds

    def run_clean(self, run: list[EpisodeResult]) -> bool:
        laps = sum(e.laps for e in run)
        return laps == self.laps_per_run and not any(e.collision for e in run)

    @property
    def clean_runs(self) -> int:
        """Runs that drove every lap asked for without a collision."""
        return sum(self.run_clean(run) for run in self.runs)

    @property
    def clean_share(self) -> float:
        return self.clean_runs / self.seeds

    @property
    def run_lap_times(self) -> list[float]:
        """Each run's fastest lap, s (runs without a lap left out)."""
        return [min(t) for t in ([t for e in run for t in e.lap_times] for run in self.runs) if t]

    @property
    def lap_time_range(self) -> tuple[float, float] | None:
        """(min, max) of the runs' fastest laps, s: the spread over seeds."""
        times = self.run_lap_times
        return (min(times), max(times)) if times else None

    @property
    def clean_laps(self) -> int:
        """Laps completed; a collision ends an evaluation episode, so each was clean."""
        return sum(e.laps for e in self.episodes)

    @property
    def collisions(self) -> int:
        return sum(e.collision for e in self.episodes)

    @property
    def clean(self) -> bool:
        """Clean on every seed."""
        return self.clean_laps == self.laps_wanted and self.collisions == 0

    @property
    def lap_time(self) -> float | None:
        """The median over runs of each run's fastest lap, s (from the standing start, the
        second lap is a flying one); with one seed, the fastest lap."""
        times = self.run_lap_times
        return statistics.median(times) if times else None

    @property
    def ratio(self) -> float | None:
        """Median fastest lap / the raceline's lap time."""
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


def leaderboard_seeds(cfg: DictConfig) -> int:
    seeds = cfg.leaderboard.get("seeds", 1)
    if not isinstance(seeds, int) or seeds < 1:
        raise ValueError(f"leaderboard.seeds must be an integer >= 1, got {seeds!r}")
    return seeds


def evaluate_circuit(cfg: DictConfig | dict, name: str, device: str) -> CircuitRow:
    """The row of circuit `name` under the config's driver and evaluation rules: its
    leaderboard.seeds runs, run together as one evaluation of seeds x eval.episodes episodes
    (episode k's seed is seed + k, so run j's are seed + j x eval.episodes onwards)."""
    cfg = OmegaConf.create(cfg) if isinstance(cfg, dict) else cfg.copy()
    name_circuit(cfg.track, name)
    cfg = evaluation_config(cfg)
    seeds = leaderboard_seeds(cfg)
    cfg.eval.episodes = int(cfg.eval.episodes) * seeds
    track, episodes = run_episodes(cfg, device)
    line = getattr(track, "raceline", None)
    return CircuitRow(
        name=track.name,
        length=track.length,
        raceline_time=None if line is None else line.lap_time,
        laps_wanted=int(cfg.eval.laps) * int(cfg.eval.episodes),
        episodes=episodes,
        track=track,
        seeds=seeds,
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
    leaderboard_seeds(cfg)  # a bad value known before the first circuit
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
    """The table's last line: circuits clean on every seed (`clean_circuits`) and on at least
    one (`clean_any`), clean runs, clean laps, median ratio, collisions, progress."""
    ratios = [r.ratio for r in rows if r.ratio is not None]
    return {
        "circuits": len(rows),
        "seeds": rows[0].seeds if rows else None,
        "clean_circuits": sum(r.clean for r in rows),
        "clean_any": sum(r.clean_runs > 0 for r in rows),
        "clean_runs": sum(r.clean_runs for r in rows),
        "runs": sum(r.seeds for r in rows),
        "clean_laps": sum(r.clean_laps for r in rows),
        "laps_wanted": sum(r.laps_wanted for r in rows),
        "median_ratio": statistics.median(ratios) if ratios else None,
        "ratio_circuits": len(ratios),
        "collisions": sum(r.collisions for r in rows),
        "mean_progress": float(np.mean([r.progress for r in rows])) if rows else 0.0,
        # episodes the time limit ended before their laps: their rows understate the driver
        "time_limited": sum(e.end_reason == "time_limit" for r in rows for e in r.episodes),
    }
