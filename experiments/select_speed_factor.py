"""Choose a checkpoint's speed margin (agent.policy.speed_factor) on held-out procedural tracks.

    uv run python experiments/select_speed_factor.py CHECKPOINT.pt [--factors 1.0 0.9 0.85 0.8]
        [--sims mujoco single_track] [--seeds 30] [--first-seed 2147483748] [--laps 2]
        [--out speed_factor.csv]

A learned driver can be asked for a margin at deployment: the target speed it sends is the
actor's times a factor (f1exp.dreamer.policy). This drives the checkpoint alone on --seeds
generator circuits from --first-seed on (above training's seeds, < 2**31, and the trainer's own
evaluation seeds; the real circuits are never seen) on each simulator of --sims, at each factor,
as the leaderboard drives (nominal car, standing start, the latent's mode, the checkpoint's
contract), and picks the factor whose worse simulator laps the most circuits clean (ties: the
faster factor). One row per simulator and factor in --out.
"""

from __future__ import annotations

import argparse
import csv
import statistics
from pathlib import Path

COLUMNS = ["sim", "speed_factor", "circuits", "clean", "mean_progress", "median_lap_time"]


def base_config(checkpoint: Path, sim: str, laps: int):
    """The composed config of one simulator's evaluations, under the checkpoint's contract."""
    from f1exp.config import compose
    from f1exp.evaluation.adoption import adopt_checkpoint_contract

    cfg = compose(["agent=dreamer", f"checkpoint={checkpoint}", f"sim={sim}", "track=generator",
                   "agent.policy.latent=mode", f"eval.laps={laps}", "eval.episodes=1"])  # fmt: skip
    return adopt_checkpoint_contract(cfg, overrides=[])


def score(checkpoint: Path, sim: str, factors: list[float], seeds: list[int], laps: int) -> list:
    """One row per factor: clean circuits of `seeds` on `sim`."""
    from f1exp.agents.build import build_policy
    from f1exp.envs.factory import build_env
    from f1exp.evaluation.episodes import run_episode
    from f1exp.evaluation.harness import evaluation_config

    cfg = base_config(checkpoint, sim, laps)
    results = {f: [] for f in factors}
    policies = {}
    for seed in seeds:
        cfg.track.seed = seed
        one = evaluation_config(cfg)
        env = build_env(one)
        try:
            for f in factors:
                if f not in policies:
                    one.agent.policy.speed_factor = f
                    policies[f] = build_policy(one, env.observation_space, "cpu")
                results[f].append(run_episode(env, policies[f], seed=int(cfg.seed)))
        finally:
            env.close()
    rows = []
    for f, episodes in results.items():
        clean = [e for e in episodes if e.laps == laps and not e.collision]
        times = [min(e.lap_times) for e in clean]
        progress = statistics.mean(e.progress for e in episodes)
        lap = round(statistics.median(times), 2) if times else None
        rows.append({"sim": sim, "speed_factor": f, "circuits": len(episodes),
                     "clean": len(clean), "mean_progress": round(progress, 4),
                     "median_lap_time": lap})  # fmt: skip
    return rows


def choose(rows: list[dict]) -> float:
    """The factor whose worse simulator laps the most circuits clean; ties: the faster one."""
    by_factor: dict[float, list[int]] = {}
    for r in rows:
        by_factor.setdefault(float(r["speed_factor"]), []).append(int(r["clean"]))
    return max(by_factor, key=lambda f: (min(by_factor[f]), f))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("checkpoint", type=Path)
    ap.add_argument("--factors", type=float, nargs="+", default=[1.0, 0.9, 0.85, 0.8])
    ap.add_argument("--sims", nargs="+", default=["mujoco", "single_track"])
    ap.add_argument("--seeds", type=int, default=30)
    ap.add_argument("--first-seed", type=int, default=2**31 + 100)
    ap.add_argument("--laps", type=int, default=2)  # the leaderboard's
    ap.add_argument("--out", type=Path, default=Path("speed_factor.csv"))
    args = ap.parse_args()
    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    rows = []
    for sim in args.sims:
        rows += score(args.checkpoint.resolve(), sim, args.factors, seeds, args.laps)
        for r in rows[-len(args.factors) :]:
            print(r, flush=True)
    with args.out.open("w", newline="") as f:
        writer = csv.DictWriter(f, COLUMNS)
        writer.writeheader()
        writer.writerows(rows)
    print(f"selected: agent.policy.speed_factor={choose(rows)} ({len(seeds)} circuits per sim)")


if __name__ == "__main__":
    main()
