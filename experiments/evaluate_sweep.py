"""Evaluate every completed training run of a sweep afresh, with more episodes than its periodic
evaluation had: each run's final weights (checkpoint.pt) through f1exp-eval with the run's own
agent (its contract adopted from the checkpoint), episode k on seed k, then one f1exp-report
over the evaluations grouped by agent (IQM and 95 % intervals of progress, lap time and
collisions over the runs).

    uv run python experiments/evaluate_sweep.py SWEEP_DIR OUT_DIR [f1exp-eval overrides ...]
    uv run python experiments/evaluate_sweep.py runs/train/multirun/DATE runs/learners_eval \\
        eval.episodes=5 eval.laps=2
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

from f1exp.sweep.runs import find_runs


def evaluate(sweep: Path, out: Path, overrides: list[str], group: str) -> list[Path]:
    """One f1exp-eval per completed run of `sweep`, into out/<run name>; returns the folders."""
    done = []
    for run in find_runs([sweep]):
        checkpoint = run.path / "checkpoint.pt"
        if run.status != "completed" or not checkpoint.is_file():
            print(f"skipped {run.path.name}: {run.status}", file=sys.stderr)
            continue
        agent = run.group("agent")
        folder = out / run.path.name
        # quoted: a sweep's job folders hold '=' (agent=sac__seed=0), which Hydra's override
        # grammar reads as syntax
        cmd = [sys.executable, "-m", "f1exp.evaluate", f"agent={agent}",
               f"checkpoint='{checkpoint}'", f"hydra.run.dir='{folder}'", *overrides]  # fmt: skip
        print(" ".join(cmd[1:]), flush=True)
        subprocess.run(cmd, check=True)
        done.append(folder)
    if done:
        subprocess.run([sys.executable, "-m", "f1exp.report", str(out), "--group", group,
                        "--out", str(out)], check=True)  # fmt: skip
    return done


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("sweep", type=Path)
    ap.add_argument("out", type=Path)
    ap.add_argument("overrides", nargs="*", help="for f1exp-eval, e.g. eval.episodes=5")
    ap.add_argument("--group", default="agent", help="f1exp-report's grouping (default: agent)")
    args = ap.parse_args()
    evaluate(args.sweep, args.out, args.overrides, args.group)


if __name__ == "__main__":
    main()
