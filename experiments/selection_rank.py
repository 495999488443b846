"""How well a snapshot selection predicts the real circuits: rank correlation over snapshots.

    uv run python experiments/selection_rank.py SELECTION.csv CURVE.csv

SELECTION.csv is select_snapshot.py's (held-out generator circuits: `step`, `mean_progress`),
CURVE.csv generalist_curve.py's (the 23 real circuits: `step`, `clean_circuits`,
`mean_progress`). Over the snapshots in both, it prints Spearman's rho and Kendall's tau (with
their two-sided p-values, ties averaged) of the selection's score against each circuit measure,
and where the selection's pick and the circuits' best snapshot stand in the other's ranking.
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

from scipy import stats


def read_by_step(path: Path, columns: tuple[str, ...]) -> dict[int, dict[str, float]]:
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    missing = [c for c in ("step", *columns) if rows and c not in rows[0]]
    if not rows or missing:
        raise SystemExit(f"{path}: needs columns step, {', '.join(columns)} (missing {missing})")
    return {int(r["step"]): {c: float(r[c]) for c in columns} for r in rows}


def rank_agreement(selection: list[float], circuits: list[float]) -> dict[str, float]:
    """Spearman's rho and Kendall's tau (tau-b: ties counted) of two scores of the same
    snapshots, with p-values."""
    if len(selection) != len(circuits) or len(selection) < 3:
        raise ValueError("rank agreement needs the same >= 3 snapshots scored both ways")
    rho, p_rho = stats.spearmanr(selection, circuits)
    tau, p_tau = stats.kendalltau(selection, circuits)
    return {"spearman": float(rho), "spearman_p": float(p_rho),
            "kendall": float(tau), "kendall_p": float(p_tau)}  # fmt: skip


def rank_of(step: int, scores: dict[int, float]) -> int:
    """1 for the best score; a tie shares the best rank of its group."""
    return 1 + sum(v > scores[step] for v in scores.values())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("selection", type=Path)
    parser.add_argument("curve", type=Path)
    args = parser.parse_args()
    chosen = read_by_step(args.selection, ("mean_progress",))
    real = read_by_step(args.curve, ("clean_circuits", "mean_progress"))
    steps = sorted(set(chosen) & set(real))
    if len(steps) < 3:
        raise SystemExit(f"only {len(steps)} snapshots are in both files: need 3 or more")
    score = {s: chosen[s]["mean_progress"] for s in steps}
    print(f"{len(steps)} snapshots in both ({steps[0]} to {steps[-1]} env steps)")
    print("selection's mean progress against   spearman (p)        kendall (p)")
    for column in ("clean_circuits", "mean_progress"):
        a = rank_agreement([score[s] for s in steps], [real[s][column] for s in steps])
        print(f"  circuits' {column:<22} {a['spearman']:+.3f} ({a['spearman_p']:.3f})   "
              f"{a['kendall']:+.3f} ({a['kendall_p']:.3f})")  # fmt: skip
    clean = {s: real[s]["clean_circuits"] for s in steps}
    pick, best = max(steps, key=score.get), max(steps, key=clean.get)
    print(f"selection's pick: {pick} ({clean[pick]:.0f} circuits clean, rank "
          f"{rank_of(pick, clean)} of {len(steps)} on the circuits)")  # fmt: skip
    print(f"circuits' best: {best} ({clean[best]:.0f} clean, rank {rank_of(best, score)} of "
          f"{len(steps)} in the selection)")  # fmt: skip


if __name__ == "__main__":
    main()
