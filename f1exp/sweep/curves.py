"""Learning curves of a sweep's groups: the mean over the group's runs and its bootstrap band,
against env steps, one panel per tag."""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import numpy as np

from f1exp.sweep.stats import bootstrap_band

TAGS = ("eval/progress", "episode/progress", "eval/lap_time", "episode/return")


def group_curves(curves: list[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray]:
    """The runs' curves on one grid of steps, up to where the shortest run got (no run is
    extended past its own last point)."""
    end = min(c[0][-1] for c in curves)
    grid = np.unique(np.concatenate([c[0] for c in curves]))
    grid = grid[grid <= end]
    return grid, np.stack([np.interp(grid, c[0], c[1]) for c in curves])


def plot_groups(runs, groups: dict[Path, str], out: Path, ci, tags=TAGS) -> bool:
    """curves.png; False (nothing written) when no run has any of the tags."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = [(groups[r.path], r.scalars()) for r in runs]
    present = [t for t in tags if any(t in s for _, s in data)]
    if not present:
        return False
    fig, axes = plt.subplots(1, len(present), figsize=(5 * len(present), 4), squeeze=False)
    for ax, tag in zip(axes[0], present, strict=True):
        by_group = defaultdict(list)
        for name, scalars in data:
            if tag in scalars:
                by_group[name].append(scalars[tag][:2])
        for name, curves in sorted(by_group.items()):
            grid, ys = group_curves(curves)
            mean, low, high = bootstrap_band(ys, ci.confidence, ci.resamples, ci.seed)
            marker = "o" if len(grid) <= 12 else None  # a few evaluations: points, not a line
            ax.plot(grid, mean, marker=marker, label=f"{name} (n={len(curves)})")
            if len(curves) > 1:
                ax.fill_between(grid, low, high, alpha=0.2)
        ax.set_title(tag)
        ax.set_xlabel("env steps")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return True
