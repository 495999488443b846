"""The Hydra callback that leaves a report in every sweep's folder (conf/hydra/default.yaml).

At the end of a multirun it writes report.md, runs.csv, curves.png and profile.png
(f1exp/sweep/report.py)
from the jobs' own run records: every job, its overrides, status and objective, the failed
ones with their reason. A sweep in which a job failed ends with Hydra raising that job's error
instead of calling on_multirun_end, so the entry points call `write_pending` on their way out.
"""

from __future__ import annotations

import logging
from pathlib import Path

from hydra.experimental.callback import Callback
from omegaconf import DictConfig

log = logging.getLogger(__name__)

_pending: list = []  # (sweep folder, Bootstrap) of the multirun under way in this process


class SweepReport(Callback):
    def __init__(self, confidence: float, resamples: int, seed: int, min_runs: int) -> None:
        from f1exp.sweep.report import Bootstrap

        self.ci = Bootstrap(confidence, resamples, seed, min_runs)

    def on_multirun_start(self, config: DictConfig, **kwargs) -> None:
        _pending[:] = [(Path(config.hydra.sweep.dir), self.ci)]

    def on_multirun_end(self, config: DictConfig, **kwargs) -> None:
        write_pending()


def write_pending() -> None:
    """The report of the multirun this process ran, if it has not been written yet."""
    from f1exp.sweep.report import write_report
    from f1exp.sweep.runs import find_runs

    if not _pending:
        return
    folder, ci = _pending.pop()
    runs = find_runs([folder]) if folder.is_dir() else []
    if not runs:
        return
    paths = write_report(runs, None, folder, ci)
    failed = [r for r in runs if r.status != "completed"]
    log.info(
        "sweep: %d of %d jobs completed; report %s",
        len(runs) - len(failed), len(runs), paths["markdown"],
    )  # fmt: skip
