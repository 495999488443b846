"""Hydra's submitit launchers, made checkpointable the way submitit asks (its `checkpoint`
method): on SLURM's warning signal before a time-out or on preemption (SIGUSR2), the trainer
finishes its update and writes checkpoint.pt (f1exp/training/stop.py), then hands the signal to
submitit, which calls `checkpoint` here and requeues the job. The requeued job is the same job
with `resume=` its own folder: it continues from the checkpoint, in the same folder, and keeps
the run's original `.hydra/` record (its own goes to `.hydra/requeued_DATE/`).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from hydra_plugins.hydra_submitit_launcher.submitit_launcher import (
    BaseSubmititLauncher,
    LocalLauncher,
    SlurmLauncher,
)

from f1exp.config import PARALLEL_JOBS


def continuation(overrides: list[str], run_dir: Path) -> list[str]:
    """The overrides of the requeued job: the original ones, resuming from run_dir."""
    kept = [o for o in overrides if not o.startswith(("resume=", "hydra.output_subdir="))]
    if not (run_dir / "checkpoint.pt").is_file():
        return kept  # stopped before its first checkpoint: start again
    return [
        *kept,
        f"resume='{run_dir}'",  # quoted: a sweep folder's name holds '='
        "hydra.output_subdir=.hydra/requeued_${now:%Y-%m-%d_%H-%M-%S}",
    ]


class _Requeueing(BaseSubmititLauncher):
    def checkpoint(self, sweep_overrides: list[str], *args: Any, **kwargs: Any) -> Any:
        import submitit
        from hydra.core.hydra_config import HydraConfig

        run_dir = Path(HydraConfig.get().runtime.output_dir)
        again = continuation(list(sweep_overrides), run_dir)
        return submitit.helpers.DelayedSubmission(self, again, *args, **kwargs)


class RequeueingSlurmLauncher(_Requeueing, SlurmLauncher):
    """hydra/launcher=submitit_slurm: jobs on a SLURM cluster, requeued on time-out."""


class RequeueingLocalLauncher(_Requeueing, LocalLauncher):
    """hydra/launcher=submitit_local: the same code path as a process per job on this machine.
    All of a sweep's jobs run at once, so each takes its share of the cores."""

    def launch(self, job_overrides, initial_job_idx):
        os.environ[PARALLEL_JOBS] = str(len(job_overrides))  # the job processes inherit it
        return super().launch(job_overrides, initial_job_idx)
