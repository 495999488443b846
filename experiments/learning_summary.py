"""Summarise a training run from its TensorBoard events: when the first collision-free
evaluation lap came (env steps and wall-clock minutes from the run's first event), and the
evaluation lap times.

    uv run python experiments/learning_summary.py RUN_DIR
"""

from __future__ import annotations

import argparse
from pathlib import Path

from tensorboard.backend.event_processing.event_accumulator import EventAccumulator


def summarise(run_dir: Path) -> dict:
    acc = EventAccumulator(str(run_dir / "tb"), size_guidance={"scalars": 0})
    acc.Reload()
    tags = acc.Tags()["scalars"]
    start = min(acc.Scalars(t)[0].wall_time for t in tags)
    progress = acc.Scalars("eval/progress")
    collisions = {e.step: e.value for e in acc.Scalars("eval/collision_rate")}
    laps = acc.Scalars("eval/lap_time") if "eval/lap_time" in tags else []
    first = next((e for e in progress if e.value >= 1.0 and collisions.get(e.step) == 0.0), None)
    return {
        "first_lap_step": first.step if first else None,
        "first_lap_minutes": round((first.wall_time - start) / 60, 1) if first else None,
        "eval": [(e.step, round(e.value, 3), collisions.get(e.step)) for e in progress],
        "eval_lap_times": [(e.step, round(e.value, 2)) for e in laps],
        "minutes_total": round((progress[-1].wall_time - start) / 60, 1),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("run_dir", type=Path)
    for k, v in summarise(ap.parse_args().run_dir).items():
        print(f"{k}: {v}")


if __name__ == "__main__":
    main()
