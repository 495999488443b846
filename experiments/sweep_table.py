"""A sweep's result table (markdown) from its runs' TensorBoard events, grouped by a config key.

    uv run python experiments/sweep_table.py runs/train/multirun/DATE [...] --group encoder

Per run: env steps to the first collision-free evaluation lap, the last evaluation's progress
and lap time, the mean training-episode progress over the last `--tail` env steps, updates per
wall-clock second (train/updates over the run's wall time: it depends on what else ran on the
machine, so compare it only between runs that ran side by side) and the agent's parameters
(rebuilt from the run's saved config). Per group: the mean and, over several seeds, the
min-max spread.
"""

from __future__ import annotations

import argparse
from collections import defaultdict
from pathlib import Path

import numpy as np
from learning_summary import summarise  # experiments/: run as a script from here
from omegaconf import OmegaConf
from plot_curves import find_runs, group_of
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator


def parameters(run: Path) -> int:
    import gymnasium as gym
    import torch

    from f1exp.dreamer import build_agent
    from f1exp.sensors.observation import observation_space

    cfg = OmegaConf.load(run / ".hydra" / "config.yaml")
    space = observation_space(int(cfg.env.lidar.beams), int(cfg.env.lidar.downsample))
    act = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
    agent = build_agent(cfg, space, act, torch.device("cpu"))
    return sum(p.numel() for p in agent.parameters())


def run_row(run: Path, tail: int) -> dict:
    acc = EventAccumulator(str(run / "tb"), size_guidance={"scalars": 0})
    acc.Reload()
    summary = summarise(run)
    progress = acc.Scalars("eval/progress")
    last_step = progress[-1].step
    laps = dict(summary["eval_lap_times"])  # step -> lap time (s) of the evaluations that lapped
    episodes = [e.value for e in acc.Scalars("episode/progress") if e.step > last_step - tail]
    updates = acc.Scalars("train/updates")
    wall = updates[-1].wall_time - updates[0].wall_time
    return {
        "first_lap": summary["first_lap_step"],
        "eval_progress": progress[-1].value,
        "eval_lap_time": laps.get(last_step),
        "episode_progress": float(np.mean(episodes)) if episodes else float("nan"),
        "updates_per_s": (updates[-1].value - updates[0].value) / wall if wall > 0 else None,
        "params": parameters(run),
        "steps": last_step,
    }


def spread(values: list, fmt: str) -> str:
    known = [v for v in values if v is not None]
    if not known:
        return "-"
    text = fmt.format(np.mean(known))
    if len(values) > 1:
        text += f" ({fmt.format(min(known))}-{fmt.format(max(known))})"
    return text + (f", {len(values) - len(known)} of {len(values)} none" if None in values else "")


def table(rows: dict[str, list[dict]]) -> str:
    head = "| group | runs | env steps to first lap | final eval progress | final eval lap (s) "
    head += "| training-episode progress, last steps | updates/s | parameters |"
    lines = [head, "|" + "---|" * 8]
    for name, rs in sorted(rows.items()):
        first = [r["first_lap"] for r in rs]
        lines.append(
            f"| {name} | {len(rs)} | "
            f"{spread(first, '{:,.0f}') if any(f is not None for f in first) else 'none'} | "
            f"{spread([r['eval_progress'] for r in rs], '{:.2f}')} | "
            f"{spread([r['eval_lap_time'] for r in rs], '{:.1f}')} | "
            f"{spread([r['episode_progress'] for r in rs], '{:.3f}')} | "
            f"{spread([r['updates_per_s'] for r in rs], '{:.2f}')} | "
            f"{spread([r['params'] / 1e6 for r in rs], '{:.2f}')} M |"
        )
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("paths", nargs="+", type=Path)
    ap.add_argument("--group", default="encoder", help="config group or key to group runs by")
    ap.add_argument("--tail", type=int, default=5000, help="env steps for episode progress")
    args = ap.parse_args()
    runs = find_runs(args.paths)
    if not runs:
        raise SystemExit(f"no TensorBoard event files under {[str(p) for p in args.paths]}")
    rows = defaultdict(list)
    for run in runs:
        row = run_row(run, args.tail)
        rows[group_of(run, args.group)].append(row)
        print(f"{run}: {row}")
    print()
    print(table(rows))


if __name__ == "__main__":
    main()
