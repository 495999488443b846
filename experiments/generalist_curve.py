"""Zero-shot circuits against env steps: each snapshot of a training run on the real circuits.

    uv run python experiments/generalist_curve.py SNAPSHOT.pt [SNAPSHOT.pt ...] --out DIR
        [--sim single_track] [overrides ...]

Each SNAPSHOT is a checkpoint of one run at some env step (checkpoint.pt copies, or their
`python -m f1exp.checkpoint --weights-only` exports). For each, f1exp-leaderboard runs
the agent on leaderboard.circuits (all 23 by default; its preset: nominal car, standing start,
the 8 m/s envelope) with the observation scaling the agent was trained with; DIR/step_N/ keeps
its table, and DIR/curve.csv and DIR/curve.png the totals against env steps and training
minutes. Overrides go to every leaderboard run (e.g. eval.laps=1 'leaderboard.circuits=[A,B]').
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
COLUMNS = ["step", "training_minutes", "clean_circuits", "circuits", "median_ratio",
           "mean_progress", "collisions"]  # fmt: skip


def snapshot_facts(path: Path) -> tuple[int, float, float]:
    """(env step, training minutes, env.speed_scale) of a checkpoint."""
    from f1exp.checkpoint import load_checkpoint

    payload = load_checkpoint(path)
    counters = payload["counters"]
    scale = float(payload["config"]["env"]["speed_scale"])
    return int(counters["step"]), float(counters.get("seconds", 0.0)) / 60.0, scale


def evaluate(path: Path, out: Path, sim: str, overrides: list[str]) -> dict:
    step, minutes, scale = snapshot_facts(path)
    folder = out / f"step_{step}"
    cmd = [sys.executable, "-m", "f1exp.leaderboard", "agent=dreamer", f"checkpoint={path}",
           f"sim={sim}", f"env.speed_scale={scale}", f"leaderboard.out={folder}",
           f"hydra.run.dir={folder}/run", *overrides]  # fmt: skip
    subprocess.run(cmd, check=True, cwd=REPO)
    summary = json.loads((folder / "results.json").read_text())["summary"]
    return {"step": step, "training_minutes": round(minutes, 1), **summary}


def plot(rows: list[dict], path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    steps = [r["step"] for r in rows]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.5))
    a.plot(steps, [r["clean_circuits"] for r in rows], "o-")
    a.set(xlabel="env steps", ylabel="circuits lapped clean", ylim=(0, rows[0]["circuits"]))
    b.plot(steps, [r["mean_progress"] for r in rows], "o-")
    b.set(xlabel="env steps", ylabel="mean progress (laps)", ylim=(0, None))
    for ax in (a, b):
        ax.grid(alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("snapshots", nargs="+", type=Path)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--sim", default="single_track")
    ap.add_argument("overrides", nargs="*")
    args, extra = ap.parse_known_args()
    overrides = [*args.overrides, *extra]
    args.out.mkdir(parents=True, exist_ok=True)
    table = args.out / "curve.csv"
    done = {}
    if table.exists():  # a rerun adds snapshots to the curve
        done = {int(r["step"]): r for r in csv.DictReader(table.open())}
    for path in args.snapshots:
        row = evaluate(path.resolve(), args.out.resolve(), args.sim, overrides)
        done[row["step"]] = {k: row.get(k) for k in COLUMNS}
        rows = [done[s] for s in sorted(done)]
        with table.open("w", newline="") as f:
            writer = csv.DictWriter(f, COLUMNS)
            writer.writeheader()
            writer.writerows(rows)
        numeric = [{k: float(v) if v not in (None, "") else 0.0 for k, v in r.items()}
                   for r in rows]  # fmt: skip
        plot(numeric, args.out / "curve.png", f"zero-shot on the real circuits, sim={args.sim}")
        clean = f"{row['clean_circuits']}/{row['circuits']} clean"
        print(f"step {row['step']}: {clean}, median ratio {row['median_ratio']}, "
              f"mean progress {row['mean_progress']:.3f}")  # fmt: skip


if __name__ == "__main__":
    main()
