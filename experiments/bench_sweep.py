"""Sweep throughput: the same smoke-sized training jobs with Hydra's basic launcher (one after
another), with hydra/launcher=joblib (side by side, each taking cores // n_jobs torch
threads) and with hydra/launcher=submitit_local (a process per job, all at once, each taking
cores // jobs threads), wall clock per sweep, medians of `--repeats` interleaved rounds, and
the ratio to the basic launcher.

    uv run python experiments/bench_sweep.py                 # 4 jobs, joblib with 2 at a time
    uv run python experiments/bench_sweep.py --jobs 4 --n-jobs 2 --repeats 3

Run it alone: anything else on the machine takes cores from the parallel jobs first.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from f1exp.machine import load_average, machine_line

SMOKE = ["experiments=smoke", "trainer.steps=200", "trainer.prefill_steps=100"]
SMOKE += ["trainer.eval_every=200"]


def sweep(launcher: list[str], jobs: int, folder: Path) -> float:
    seeds = ",".join(str(s) for s in range(jobs))
    cmd = [sys.executable, "-m", "f1exp.train", "-m", *launcher, *SMOKE, f"seed={seeds}"]
    cmd.append(f"hydra.sweep.dir={folder}")
    started = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"sweep failed: {' '.join(cmd)}\n{done.stderr[-2000:]}")
    return time.perf_counter() - started


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--jobs", type=int, default=4, help="training jobs per sweep")
    ap.add_argument("--n-jobs", type=int, default=2, help="joblib: jobs at a time")
    ap.add_argument("--repeats", type=int, default=3, help="interleaved rounds")
    args = ap.parse_args()
    load_before = load_average()
    launchers = {
        "basic (one at a time)": [],
        f"joblib, n_jobs={args.n_jobs}": [
            "hydra/launcher=joblib",
            f"hydra.launcher.n_jobs={args.n_jobs}",
        ],
        "submitit_local (all at once)": ["hydra/launcher=submitit_local"],
    }
    times = {name: [] for name in launchers}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.repeats):
            for k, (name, launcher) in enumerate(launchers.items()):
                times[name].append(sweep(launcher, args.jobs, Path(tmp) / f"{r}_{k}"))
    print(
        f"{machine_line(load_before)}; "
        f"{args.jobs} smoke jobs (200 env steps) per sweep, {args.repeats} interleaved rounds"
    )
    print("| launcher | sweep wall clock, median (min-max) | speed-up |")
    print("|---|---|---|")
    base = statistics.median(next(iter(times.values())))
    for name, values in times.items():
        median = statistics.median(values)
        spread = f"{min(values):.1f}-{max(values):.1f}"
        print(f"| {name} | {median:.1f} s ({spread}) | {base / median:.2f}x |")


if __name__ == "__main__":
    main()
