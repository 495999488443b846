"""Pick a run's snapshot by held-out procedural tracks alone (never the real circuits).

    uv run python experiments/select_snapshot.py SNAPSHOT.pt [SNAPSHOT.pt ...] [--seeds 20]
        [--first-seed 2147483748] [--out selection.csv]

The trainer's best.pt is chosen on trainer.eval.tracks (three generator seeds for the
generalist): few enough that one lucky lap decides. This evaluates each snapshot the way the
trainer's periodic evaluation does (f1exp.training.periodic_eval: nominal car, deterministic
policy, one lap from the standing start) on --seeds generator circuits from --first-seed on,
above the seeds training draws (< 2**31) and the trainer's own evaluation seeds, and picks the
highest mean progress (ties: more clean laps).
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path
from types import SimpleNamespace

from omegaconf import OmegaConf


class NoLogger:
    def scalar(self, *args) -> None:
        pass

    def image(self, *args) -> None:
        pass


def score(path: Path, seeds: list[int]) -> dict:
    from f1exp.agents.build import policy_context
    from f1exp.checkpoint import load_checkpoint
    from f1exp.dreamer.policy import DreamerPolicy
    from f1exp.sensors.observation import ObservationContract
    from f1exp.training.periodic_eval import PeriodicEvaluator

    payload = load_checkpoint(path)
    cfg = OmegaConf.create(payload["config"])
    cfg.trainer.eval.tracks = [f"generator@{s}" for s in seeds]
    cfg.trainer.eval.episodes, cfg.trainer.eval.laps = 1, 1
    space = ObservationContract.from_env(cfg.env).observation_space()
    policy = DreamerPolicy.from_checkpoint(policy_context(cfg, space), path, frozen=False)
    # the evaluator asks a learner for its policy: here the snapshot's, fixed
    evaluator = PeriodicEvaluator(cfg, SimpleNamespace(policy=lambda: policy), path.parent)
    summary = evaluator(int(payload["counters"]["step"]), NoLogger())
    return {
        "snapshot": str(path),
        "step": int(payload["counters"]["step"]),
        "mean_progress": round(float(summary["mean_progress"]), 4),
        "clean_laps": int(summary["total_laps"]),
        "collision_rate": round(float(summary["collision_rate"]), 3),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("snapshots", nargs="+", type=Path)
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--first-seed", type=int, default=2**31 + 100)
    ap.add_argument("--out", type=Path, default=Path("selection.csv"))
    args = ap.parse_args()
    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    rows = []
    for path in args.snapshots:
        rows.append(score(path, seeds))
        print(rows[-1], flush=True)
    with args.out.open("w", newline="") as f:
        writer = csv.DictWriter(f, list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    best = max(rows, key=lambda r: (r["mean_progress"], r["clean_laps"]))
    print(f"selected: {best['snapshot']} (step {best['step']}, mean progress "
          f"{best['mean_progress']}, {best['clean_laps']}/{len(seeds)} laps)")  # fmt: skip


if __name__ == "__main__":
    main()
