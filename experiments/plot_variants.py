"""Circuits against env steps for several training variants, one panel per simulator.

    uv run python experiments/plot_variants.py --out variants.png \
        --curve "seed 2" mujoco sim_mix/seed2_ema/snapshots_1seed.csv raw_mujoco_clean \
        --curve "seed 2" single_track sim_mix/seed2_ema/snapshots_1seed.csv raw_single_track_clean

Each --curve is LABEL SIM CSV COLUMN: a table with one row per snapshot, its env step in a
`step` or `env_steps` column (generalist_curve.py's curve.csv, a snapshot loop's table) and the
circuits lapped clean in COLUMN. The same LABEL keeps its colour on every panel, so one variant
reads across the simulators.
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

STEP_COLUMNS = ("step", "env_steps")


def read_curve(path: Path, column: str) -> tuple[list[int], list[float]]:
    """(env steps, values of `column`) of a snapshot table, sorted by step."""
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no rows")
    step_key = next((k for k in STEP_COLUMNS if k in rows[0]), None)
    if step_key is None:
        raise ValueError(f"{path}: no step column (one of {STEP_COLUMNS}); has {list(rows[0])}")
    if column not in rows[0]:
        raise ValueError(f"{path}: no column {column!r}; has {list(rows[0])}")
    pairs = sorted((int(float(r[step_key])), float(r[column])) for r in rows)
    return [s for s, _ in pairs], [v for _, v in pairs]


def plot(curves: list[tuple[str, str, Path, str]], out: Path, total: int, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sims = list(dict.fromkeys(sim for _, sim, _, _ in curves))
    labels = list(dict.fromkeys(label for label, _, _, _ in curves))
    colours = {label: f"C{i}" for i, label in enumerate(labels)}
    fig, axes = plt.subplots(1, len(sims), figsize=(5 * len(sims), 3.8), squeeze=False)
    for ax, sim in zip(axes[0], sims, strict=True):
        for label, curve_sim, path, column in curves:
            if curve_sim == sim:
                steps, values = read_curve(path, column)
                ax.plot(steps, values, "o-", ms=3, color=colours[label], label=label)
        ax.set(title=f"sim={sim}", xlabel="env steps of the run", ylim=(0, total))
        ax.set_ylabel(f"circuits clean (of {total})")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--curve", nargs=4, action="append", required=True,
                    metavar=("LABEL", "SIM", "CSV", "COLUMN"))  # fmt: skip
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--circuits", type=int, default=23, help="the y axis' top")
    ap.add_argument("--title", default="zero-shot circuits against env steps")
    args = ap.parse_args()
    curves = [(label, sim, Path(path), column) for label, sim, path, column in args.curve]
    plot(curves, args.out, args.circuits, args.title)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
