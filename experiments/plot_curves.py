"""Learning curves from TensorBoard event files -> PNG.

    uv run python experiments/plot_curves.py RUN_DIR [RUN_DIR ...] --out curves.png
    uv run python experiments/plot_curves.py runs/train/multirun/DATE --group encoder --out enc.png

Each RUN_DIR is a training run directory or a folder holding many (a multirun): every run found
below it is drawn; with --group, runs are grouped by that config group or key (as each run
recorded it when it started) and drawn as each run thin and the group's median with its runs'
min-max band. f1exp-report draws the same picture with its tables.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from f1exp.sweep.curves import plot_groups
from f1exp.sweep.runs import find_runs


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("paths", nargs="+", type=Path)
    ap.add_argument(
        "--group", default=None, help="config group (encoder) or key (trainer.train_ratio)"
    )
    ap.add_argument("--out", type=Path, default=Path("curves.png"))
    args = ap.parse_args()
    runs = [r for r in find_runs(args.paths) if (r.path / "tb").is_dir()]
    if not runs:
        raise SystemExit(f"no TensorBoard event files under {[str(p) for p in args.paths]}")
    groups = {r.path: r.group(args.group) for r in runs}
    plot_groups(runs, groups, args.out)
    print(f"wrote {args.out} from {len(runs)} run(s)")


if __name__ == "__main__":
    main()
