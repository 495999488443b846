"""The performance profile of a sweep's groups (Agarwal et al. 2021, rliable): for every value
of final evaluation progress, the fraction of the group's finished runs that went further. A
curve to the right of another is better at every threshold; where two cross, neither wins."""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import numpy as np

from f1exp.sweep.stats import run_fractions

POINTS = 101  # thresholds from 0 to the best run's progress
SCORE = "final_progress"


def profiles(rows: list[dict], points: int = POINTS) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """(thresholds, group -> fraction of its finished runs above each)."""
    by_group = defaultdict(list)
    for row in rows:
        if row["status"] in ("completed", "unknown") and row[SCORE] is not None:
            by_group[row["group"]].append(float(row[SCORE]))
    if not by_group:
        return np.array([]), {}
    top = max(max(v) for v in by_group.values())
    thresholds = np.linspace(0.0, max(top, 1e-9), points)
    return thresholds, {g: run_fractions(v, thresholds) for g, v in sorted(by_group.items())}


def plot_profiles(rows: list[dict], out: Path) -> bool:
    """profile.png; False (nothing written) when no finished run has a final evaluation."""
    thresholds, by_group = profiles(rows)
    if not by_group:
        return False
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = defaultdict(int)
    for row in rows:
        if row["status"] in ("completed", "unknown") and row[SCORE] is not None:
            runs[row["group"]] += 1
    fig, ax = plt.subplots(figsize=(6, 4))
    for name, fractions in by_group.items():
        ax.step(thresholds, fractions, where="post", label=f"{name} (n={runs[name]})")
    ax.set_xlabel(r"final evaluation progress (laps) $\tau$")
    ax.set_ylabel(r"fraction of runs with progress $> \tau$")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return True
