"""Summarise a training run from its TensorBoard events: when the first collision-free
evaluation lap came (env steps, and training minutes as the trainer logged them), and the
evaluation lap times.

    uv run python experiments/learning_summary.py RUN_DIR
"""

from __future__ import annotations

import argparse
from pathlib import Path

from f1exp.sweep.runs import first_clean_lap, read_scalars


def summarise(run_dir: Path) -> dict:
    scalars = read_scalars(run_dir / "tb")
    steps, progress, wall = scalars["eval/progress"]
    collisions = dict(zip(*scalars["eval/collision_rate"][:2], strict=True))
    laps = scalars.get("eval/lap_time")
    minutes = scalars.get("eval/first_lap_minutes")
    return {
        "first_lap_step": first_clean_lap(scalars),
        "first_lap_minutes": round(float(minutes[1][0]), 1) if minutes is not None else None,
        "eval": [
            (int(s), round(v, 3), collisions.get(s)) for s, v in zip(steps, progress, strict=True)
        ],
        "eval_lap_times": []
        if laps is None
        else [(int(s), round(v, 2)) for s, v in zip(*laps[:2], strict=True)],
        "minutes_total": round((wall[-1] - min(w[2][0] for w in scalars.values())) / 60, 1),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("run_dir", type=Path)
    for k, v in summarise(ap.parse_args().run_dir).items():
        print(f"{k}: {v}")


if __name__ == "__main__":
    main()
