"""`f1exp-report SWEEP_OR_RUN_DIR [...] [--group KEY] [--out DIR]`: the sweep report.

Reads every run below the folders (each run's run.json and TensorBoard events) and writes
report.md (per group: final evaluation as the interquartile mean with a stratified bootstrap
confidence interval over seeds (rliable; from 3 runs on, below that the values), env steps and
training minutes to the first clean lap, updates/s, env steps/s; the groups at an equal env step
and at an equal training minute; failed and unfinished runs), runs.csv (one row per run),
curves.png (each run, the group's median and min-max band, against env steps and training
minutes) and profile.png (the
fraction of runs beyond each final progress). Groups: by default the runs that differ only in
their seed; `--group encoder` (a config group) or `--group agent.opt.lr` (any config key) as
each run recorded it when it started.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from f1exp.cli import DEBUG, fail, one_line


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(
        prog="f1exp-report", description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    ap.add_argument("paths", nargs="+", type=Path, help="sweep or run folders")
    ap.add_argument("--group", default=None, help="config group or key to group runs by")
    ap.add_argument(
        "--out",
        type=Path,
        default=None,
        help="folder (default: the one path given, or the folder the paths share)",
    )
    ap.add_argument("--confidence", type=float, default=0.95, help="of the bootstrap interval")
    ap.add_argument("--resamples", type=int, default=10000, help="bootstrap resamples")
    ap.add_argument("--seed", type=int, default=0, help="of the bootstrap resampling")
    ap.add_argument(
        "--min-runs", type=int, default=3, help="fewer runs in a group: the values, no interval"
    )
    args = ap.parse_args(argv)
    from f1exp.sweep.report import Bootstrap, write_report
    from f1exp.sweep.runs import find_runs

    try:
        out = args.out or default_out(args.paths)
        runs = find_runs(args.paths)
        if not runs:
            raise FileNotFoundError(f"no runs (run.json or TensorBoard events) under {args.paths}")
        ci = Bootstrap(args.confidence, args.resamples, args.seed, args.min_runs)
        paths = write_report(runs, args.group, out, ci)
    except (OSError, ValueError) as err:
        if os.environ.get(DEBUG):
            raise
        fail("f1exp-report", one_line(err))
    print(paths["markdown"].read_text())
    print("wrote " + ", ".join(str(p) for p in paths.values()), file=sys.stderr)


def default_out(paths: list[Path]) -> Path:
    """Where the report goes without --out: the one folder given, else the deepest folder the
    given ones share (a sweep's folder, runs/train), never a repository's root or "/", where a
    report would land among the sources (and be committed with them)."""
    if len(paths) == 1:
        return paths[0]
    shared = Path(os.path.commonpath([p.resolve() for p in paths]))
    if shared == Path(shared.anchor) or (shared / ".git").exists():
        raise ValueError(
            f"the folders given share only {shared}: name the report's folder with --out DIR"
        )
    return shared


if __name__ == "__main__":
    main()
