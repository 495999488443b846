"""Sweeps through Hydra's launcher plugins, as real jobs."""

import subprocess
import sys
from datetime import datetime

from f1exp.config import cores

SMOKE = ["experiments=smoke", "trainer.steps=200", "trainer.prefill_steps=100"]
SMOKE += ["trainer.eval_every=200"]


def log_span(log):
    """(first, last) timestamp of a job's log lines: [2026-12-15 01:29:04,347][...]."""
    stamps = [line[1:24] for line in log.read_text().splitlines() if line.startswith("[20")]
    parse = [datetime.strptime(s, "%Y-%m-%d %H:%M:%S,%f") for s in stamps]
    return parse[0], parse[-1]


def test_joblib_runs_jobs_side_by_side_sharing_the_cores(tmp_path):
    cmd = [sys.executable, "-m", "f1exp.train", "-m", "hydra/launcher=joblib", *SMOKE,
           "seed=0,1", f"hydra.sweep.dir={tmp_path}"]  # fmt: skip
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "deprecated" not in done.stderr  # the schema-matching warning is ours to silence
    logs = sorted(tmp_path.glob("*/train.log"))
    assert len(logs) == 2
    for log in logs:  # n_jobs = cores by default, so cores // n_jobs threads each
        assert f"torch threads: {max(1, cores() // min(2, cores()))}" in log.read_text()
        assert (log.parent / "checkpoint.pt").exists()
    (a0, a1), (b0, b1) = (log_span(log) for log in logs)
    assert a0 < b1 and b0 < a1, "the two jobs did not overlap in time"
