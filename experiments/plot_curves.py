"""Learning curves from TensorBoard event files -> PNG.

    uv run python experiments/plot_curves.py RUN_DIR [RUN_DIR ...] --out curves.png
    uv run python experiments/plot_curves.py runs/train/multirun/DATE --group encoder --out enc.png

Each RUN_DIR is a training run directory (its events are under RUN_DIR/tb) or a folder holding
many (a multirun): every run found below it is drawn; with --group, runs are grouped by the value
of that config key (read from the run's .hydra/config.yaml) and drawn as mean and min-max band.
"""

from __future__ import annotations

import argparse
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from omegaconf import OmegaConf  # noqa: E402
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator  # noqa: E402

TAGS = ("eval/progress", "episode/progress", "eval/lap_time", "episode/return")


def find_runs(paths: list[Path]) -> list[Path]:
    runs = []
    for p in paths:
        runs += sorted({e.parent.parent for e in p.rglob("events.out.tfevents.*")})
    return runs


def read_scalars(run: Path) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    acc = EventAccumulator(str(run / "tb"), size_guidance={"scalars": 0})
    acc.Reload()
    out = {}
    for tag in acc.Tags()["scalars"]:
        events = acc.Scalars(tag)
        out[tag] = (np.array([e.step for e in events]), np.array([e.value for e in events]))
    return out


def group_of(run: Path, key: str | None) -> str:
    """The run's value of `key`: a config group's choice (`encoder`, as the run's
    .hydra/hydra.yaml records it) or any config key (`trainer.train_ratio`)."""
    if key is None:
        return run.name
    hydra_file = run / ".hydra" / "hydra.yaml"
    if "." not in key and hydra_file.exists():
        choice = OmegaConf.select(OmegaConf.load(hydra_file), f"hydra.runtime.choices.{key}")
        if choice is not None:
            return str(choice)
    cfg = OmegaConf.load(run / ".hydra" / "config.yaml")
    return str(OmegaConf.select(cfg, key))


def plot(runs: list[Path], group: str | None, out: Path, tags=TAGS) -> None:
    data = [(group_of(r, group), read_scalars(r)) for r in runs]
    fig, axes = plt.subplots(1, len(tags), figsize=(5 * len(tags), 4), squeeze=False)
    for ax, tag in zip(axes[0], tags, strict=True):
        groups = defaultdict(list)
        for name, scalars in data:
            if tag in scalars:
                groups[name].append(scalars[tag])
        for name, curves in sorted(groups.items()):
            grid = np.unique(np.concatenate([c[0] for c in curves]))
            ys = np.stack([np.interp(grid, c[0], c[1]) for c in curves])
            # markers where there are few points (a lap time logged once is a point, not a line)
            marker = "o" if len(grid) <= 12 else None
            ax.plot(grid, ys.mean(0), marker=marker, label=f"{name} (n={len(curves)})")
            if len(curves) > 1:
                ax.fill_between(grid, ys.min(0), ys.max(0), alpha=0.2)
        ax.set_title(tag)
        ax.set_xlabel("env steps")
        ax.grid(alpha=0.3)
        if groups:
            ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out} from {len(runs)} run(s)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("paths", nargs="+", type=Path)
    ap.add_argument(
        "--group", default=None, help="config group (encoder) or key (trainer.train_ratio)"
    )
    ap.add_argument("--out", type=Path, default=Path("curves.png"))
    args = ap.parse_args()
    runs = find_runs(args.paths)
    if not runs:
        raise SystemExit(f"no TensorBoard event files under {[str(p) for p in args.paths]}")
    plot(runs, args.group, args.out)


if __name__ == "__main__":
    main()
