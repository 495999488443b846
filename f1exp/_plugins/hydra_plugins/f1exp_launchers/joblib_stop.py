"""Hydra's joblib launcher, stopping like a run: a terminal's Ctrl-C reaches the whole process
group, the sweep and its loky workers alike. Each job's trainer already stops cleanly on it
(checkpoint, run.json `stopped`, one line: f1exp/training/stop.py); what must not happen is
the sweep process turning the same signal into a KeyboardInterrupt, on which joblib kills the
workers mid-checkpoint and leaves a traceback and loky's leaked-semaphore warnings.

So while its jobs run, the sweep process only takes note of the signal: it marks the sweep
stopped (jobs that had not started yet see the mark and do not start), waits for every job to
finish its stop, writes the sweep report and exits 128 + signal with one line. A second Ctrl-C
`trainer.second_ctrl_c_after` s or more after the first stops at once, as for a run.
"""

from __future__ import annotations

import os
import signal
import sys
import time
from pathlib import Path

from hydra_plugins.hydra_joblib_launcher.joblib_launcher import JoblibLauncher
from omegaconf import OmegaConf

from f1exp.config import SWEEP_STOP

MARK = ".stopped"  # in the sweep folder: the sweep was asked to stop
SIGNALS = (signal.SIGINT, signal.SIGTERM)


class StoppingJoblibLauncher(JoblibLauncher):
    """hydra/launcher=joblib (conf/hydra/launcher/joblib.yaml)."""

    def launch(self, job_overrides, initial_job_idx):
        mark = Path(self.config.hydra.sweep.dir) / MARK
        mark.unlink(missing_ok=True)  # a sweep folder used again
        os.environ[SWEEP_STOP] = str(mark)  # the workers inherit it: see f1exp/cli.py
        repeat_after = float(OmegaConf.select(self.config, "trainer.second_ctrl_c_after") or 0.0)
        caught: list[tuple[int, float]] = []  # (signal, time.monotonic()) of the first

        def note(signum, frame):
            if not caught:
                caught.append((signum, time.monotonic()))
                mark.touch()
                print(
                    f"sweep: {signal.Signals(signum).name}: every job checkpoints and stops "
                    f"(Ctrl-C again after {repeat_after:g} s: at once)",
                    file=sys.stderr,
                    flush=True,
                )
            elif signum == signal.SIGINT and time.monotonic() - caught[0][1] >= repeat_after:
                raise KeyboardInterrupt

        previous = {s: signal.signal(s, note) for s in SIGNALS}
        try:
            results = super().launch(job_overrides, initial_job_idx)
        finally:
            for s, handler in previous.items():
                signal.signal(s, handler)
        if caught:
            stopped(Path(self.config.hydra.sweep.dir), caught[0][0])
        return results


def stopped(folder: Path, signum: int) -> None:
    """The sweep's report and one line, then exit 128 + signal (as a stopped run does)."""
    from f1exp.sweep.callbacks import write_pending
    from f1exp.sweep.runs import find_runs

    write_pending()
    runs = find_runs([folder])
    held = sum(r.status == "stopped" and (r.path / "checkpoint.pt").is_file() for r in runs)
    print(
        f"sweep stopped by {signal.Signals(signum).name}: {held} of {len(runs)} jobs stopped "
        f"with a checkpoint (continue one with resume=JOB_DIR); report in {folder}",
        file=sys.stderr,
    )
    sys.exit(128 + signum)
