"""Learning curves of a sweep's groups against env steps, one panel per tag, and the evaluation
against training minutes where the runs logged them (eval/minutes): each run's own curve thin,
the group's median thick with the band between its runs' lowest and highest value (min-max:
with a handful of seeds a quantile band would only restate them)."""

from __future__ import annotations

import warnings
from collections import defaultdict
from pathlib import Path

import numpy as np

TAGS = ("eval/progress", "episode/progress", "eval/lap_time", "episode/return")
POINTS = 200  # of the common step grid the runs' curves are interpolated onto
CAPTION = "thin: each run; thick: the group's median; band: the runs' min-max"
# runs whose last steps differ more than this factor (learners of unlike cost per step, run for
# equal minutes) share a log step axis, so the shortest is not a sliver at the left
LOG_SPAN = 4.0
MINUTES = "eval/progress against training minutes"  # the panel read from eval/minutes


def group_curves(
    curves: list[tuple[np.ndarray, np.ndarray]], points: int = POINTS
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(grid, runs x grid, median, low, high): every run interpolated onto one grid of steps
    from the first run's start to the last run's end. A run counts only within its own steps
    (no run is extended past its last point), so a short run does not cut the others short."""
    start = min(float(s[0]) for s, _ in curves)
    end = max(float(s[-1]) for s, _ in curves)
    grid = np.linspace(start, end, points) if end > start else np.array([start])
    ys = np.stack([
        np.where((grid >= s[0]) & (grid <= s[-1]), np.interp(grid, s, v), np.nan)
        for s, v in curves
    ])  # fmt: skip
    with warnings.catch_warnings():  # no run covers a point: NaN there, drawn as a gap
        warnings.simplefilter("ignore", RuntimeWarning)
        return grid, ys, np.nanmedian(ys, 0), np.nanmin(ys, 0), np.nanmax(ys, 0)


def plot_groups(runs, groups: dict[Path, str], out: Path, tags=TAGS) -> bool:
    """curves.png; False (nothing written) when no run has any of the tags."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = [(groups[r.path], _with_minutes(r.scalars())) for r in runs]
    present = [t for t in (*tags, MINUTES) if any(t in s for _, s in data)]
    if not present:
        return False
    fig, axes = plt.subplots(1, len(present), figsize=(5 * len(present), 4.3), squeeze=False)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, tag in zip(axes[0], present, strict=True):
        by_group = defaultdict(list)
        for name, scalars in data:
            if tag in scalars:
                by_group[name].append(scalars[tag][:2])
        for k, (name, curves) in enumerate(sorted(by_group.items())):
            colour = colours[k % len(colours)]
            for steps, values in curves:  # the run's own points, not the grid's
                few = len(steps) <= 12  # a few evaluations: points, not a line
                ax.plot(steps, values, color=colour, lw=0.7, alpha=0.5, marker="." if few else None)
            grid, _, median, low, high = group_curves(curves)
            marker = "o" if len(grid) == 1 else None
            ax.plot(grid, median, color=colour, lw=2, marker=marker,
                    label=f"{name} (n={len(curves)})")  # fmt: skip
            if len(curves) > 1:
                ax.fill_between(grid, low, high, color=colour, alpha=0.2)
        ax.set_title(tag)
        ends = [s[tag][0][-1] for _, s in data if tag in s and len(s[tag][0])]
        if tag == MINUTES:
            ax.set_xlabel("training minutes")
        else:
            ax.set_xlabel("env steps")
            if ends and min(ends) > 0 and max(ends) / min(ends) > LOG_SPAN:
                ax.set_xscale("log")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(CAPTION, fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return True


def _with_minutes(scalars: dict) -> dict:
    """The scalars, and eval/progress keyed by the training minute of each evaluation."""
    if "eval/minutes" not in scalars or "eval/progress" not in scalars:
        return scalars
    minutes = dict(zip(*scalars["eval/minutes"][:2], strict=True))
    steps, progress, _ = scalars["eval/progress"]
    pairs = sorted((minutes[s], v) for s, v in zip(steps, progress, strict=True) if s in minutes)
    if not pairs:
        return scalars
    x, y = (np.array(c) for c in zip(*pairs, strict=True))
    return {**scalars, MINUTES: (x, y)}
