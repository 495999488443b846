"""Reading runs back: the run folders below a path, each run's record (run.json), its group in
a sweep (from the record the run wrote when it started, so a resumed or requeued job stays in
its group), and its TensorBoard curves."""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from omegaconf import OmegaConf

from f1exp import run_record
from f1exp.sweep.matched import points

# A run that wrote no run.json (before the record existed) is known only by its events.
LEGACY = "unknown"


@dataclass
class Run:
    path: Path
    status: str
    record: dict = field(default_factory=dict)
    _scalars: dict | None = field(default=None, repr=False, compare=False)

    @property
    def error(self) -> str | None:
        return self.record.get("error")

    def group(self, key: str | None) -> str:
        """The run's value of `key`: a config group's choice (`encoder`) as the run recorded
        it when it started, or any config key (`agent.opt.lr`) of its original config."""
        if key is None:
            return self.path.name
        choices = self.record.get("choices") or _hydra_choices(self.path)
        if key in choices:
            return str(choices[key])
        config = self.path / ".hydra" / "config.yaml"
        if not config.is_file():
            raise ValueError(f"{self.path}: no .hydra/config.yaml to read {key!r} from")
        value = OmegaConf.select(OmegaConf.load(config), key, default="<unset>")
        if value == "<unset>":
            raise ValueError(f"--group {key}: no such config group or key in {config}")
        return str(value)

    def scalars(self) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """TensorBoard scalars: tag -> (steps, values, wall times); read once (the report's
        tables, curves and comparisons all ask)."""
        if self._scalars is None:
            tb = self.path / "tb"
            self._scalars = read_scalars(tb) if tb.is_dir() else {}
        return self._scalars


def _hydra_choices(path: Path) -> dict:
    hydra = path / ".hydra" / "hydra.yaml"
    if not hydra.is_file():
        return {}
    return dict(OmegaConf.select(OmegaConf.load(hydra), "hydra.runtime.choices") or {})


def find_runs(paths: list[Path]) -> list[Run]:
    """Every run below the paths: a folder with a run.json, or (older runs) TensorBoard events."""
    found = {}
    for root in paths:
        root = Path(root)
        if not root.exists():
            raise FileNotFoundError(f"{root}: no such folder")
        for record in root.rglob(run_record.FILE):
            found[record.parent] = record.parent
        for events in root.rglob("events.out.tfevents.*"):
            folder = events.parent.parent  # RUN/tb/events...
            found.setdefault(folder, folder)
    runs = []
    for folder in sorted(found):
        record = run_record.read(folder)
        runs.append(Run(folder, record["status"] if record else LEGACY, record or {}))
    return runs


def read_scalars(tb_dir: Path) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    logging.getLogger("tensorboard").setLevel(logging.WARNING)  # not a line per event file

    acc = EventAccumulator(str(tb_dir), size_guidance={"scalars": 0})
    acc.Reload()
    out = {}
    for tag in acc.Tags()["scalars"]:
        events = acc.Scalars(tag)
        out[tag] = tuple(
            np.array([getattr(e, f) for e in events], dtype=float)
            for f in ("step", "value", "wall_time")
        )
    return out


def first_clean_lap(scalars: dict) -> int | None:
    """The env step of the first evaluation that lapped without a collision."""
    return next((p.step for p in points(scalars) if p.clean), None)


def last(scalars: dict, tag: str) -> float | None:
    return float(scalars[tag][1][-1]) if tag in scalars else None
