"""run.json: a run's own record of what it is and how it ended, beside Hydra's `.hydra/`.

Every entry point writes it in its run folder: `running` when the job starts (with the command
line's overrides and the config group choices), then `completed` (with the objective returned
to Hydra and the job's result), `failed` (with the one-line error) or `stopped` (on a signal,
checkpoint written). A job killed outright stays `running`: the sweep report lists it as
unfinished. A resumed or requeued run keeps the record's first overrides and choices (what the
run is) and appends each continuation to `continued`, so it stays in its true sweep group.
"""

from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

FILE = "run.json"
STATUSES = ("running", "completed", "failed", "stopped")


@dataclass
class Outcome:
    """What a job returns: the figure Hydra's sweepers optimise, and the details to record."""

    objective: float | None
    details: dict[str, Any] = field(default_factory=dict)


def _now() -> str:
    return time.strftime("%Y-%m-%d %H:%M:%S")


def read(run_dir: Path) -> dict | None:
    path = Path(run_dir) / FILE
    if not path.is_file():
        return None
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as err:
        raise ValueError(f"{path}: not a run record ({err})") from err


def _write(run_dir: Path, record: dict) -> None:
    """Atomically: a report reading the folder never sees half a record."""
    path = Path(run_dir) / FILE
    tmp = path.with_suffix(f".tmp{os.getpid()}")
    tmp.write_text(json.dumps(record, indent=2, default=float))
    tmp.replace(path)


def start(run_dir: Path, entry: str, overrides: list[str], choices: dict, job: dict) -> None:
    """Record a job starting; a continuation keeps what the run was started as."""
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    old = read(run_dir)
    if old is not None:
        old.setdefault("continued", []).append({"at": _now(), "overrides": overrides, **job})
        old.update(status="running", error=None)
        _write(run_dir, old)
        return
    record = {
        "entry": entry,
        "status": "running",
        "started": _now(),
        "ended": None,
        "overrides": overrides,
        "choices": choices,
        "job": job,
        "objective": None,
        "details": {},
        "error": None,
        "continued": [],
    }
    _write(run_dir, record)


def finish(run_dir: Path, status: str, **fields: Any) -> None:
    if status not in STATUSES:
        raise ValueError(f"run status must be one of {STATUSES}, got {status!r}")
    record = read(run_dir) or {}
    record.update(status=status, ended=_now(), **fields)
    _write(run_dir, record)
