"""Env steps per second of the sim backends through the full RaceEnv, in 1 or more workers.

    uv run python experiments/bench_single_track.py [--backends single_track
        single_track:planar mujoco] [--workers 1 2] [--steps 2000] [--track oval] [overrides]

A backend is a conf/sim option, `single_track:planar` the single-track backend with
sim.lidar_caster=planar. Every run drives the same seeded, smoothed random actions (the
trainer's prefill kind) in `workers` envs: 1 steps one env in this process, N > 1 steps N envs in
N worker processes (f1exp.vector, shared memory). Resets after crashes count, as in training.
Prints env steps/s of all envs together per wall second and, with one env, per CPU second of
this process (what one core delivers, whatever else runs on the machine), the best of
`--repeats` interleaved rounds (other processes only ever slow a run down), and the load average.
Not a test; experiments/bench_sim.py times the backends without the env.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from f1exp.config import compose
from f1exp.vector import make_vector_env

SMOOTHING = 0.8  # weight of the previous action in the random actions (trainer.prefill default)


def bench(overrides: list[str], workers: int, steps: int, seed: int) -> tuple[float, float, int]:
    cfg = compose(overrides)
    envs = make_vector_env(cfg, workers, "none" if workers == 1 else "process")
    rng = np.random.default_rng(seed)
    envs.reset(seed=seed)
    action = np.zeros((workers, 2), np.float32)
    for _ in range(20):  # warm-up: first steps page in code and caches
        envs.step(action)
    resets, done = 0, 0
    started, cpu = time.perf_counter(), time.process_time()
    while done < steps:
        noise = rng.uniform(-1.0, 1.0, action.shape).astype(np.float32)
        action = SMOOTHING * action + (1.0 - SMOOTHING) * noise
        _, _, terminated, truncated, _ = envs.step(action)
        resets += int(np.sum(terminated | truncated))
        done += workers
    rate = done / (time.perf_counter() - started)
    cpu_rate = done / (time.process_time() - cpu)
    envs.close()
    return rate, cpu_rate, resets


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--backends", nargs="+", default=["single_track", "single_track:planar", "mujoco"]
    )
    parser.add_argument("--workers", nargs="+", type=int, default=[1, 2])
    parser.add_argument("--steps", type=int, default=2000, help="env steps per run, all envs")
    parser.add_argument("--track", default="oval")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--repeats", type=int, default=3, help="rounds; the best one counts")
    parser.add_argument("overrides", nargs="*", help="more config overrides")
    args = parser.parse_args()
    load = ", ".join(f"{v:.2f}" for v in os.getloadavg())
    print(f"track={args.track}, {args.steps} env steps per run, best of {args.repeats}, "
          f"load average {load}")  # fmt: skip
    print("| backend | workers | env steps/s (wall) | per CPU s (1 env) | resets |")
    print("|---|---|---|---|---|")
    runs = [(b, w) for b in args.backends for w in args.workers]
    best = {run: (0.0, 0.0, 0) for run in runs}
    for _ in range(args.repeats):
        for backend, workers in runs:
            name, _, caster = backend.partition(":")
            extra = [f"sim.lidar_caster={caster}"] if caster else []
            overrides = [f"sim={name}", *extra, f"track={args.track}", *args.overrides]
            rate, cpu_rate, resets = bench(overrides, workers, args.steps, args.seed)
            old = best[(backend, workers)]
            best[(backend, workers)] = (max(old[0], rate), max(old[1], cpu_rate), resets)
    for (backend, workers), (rate, cpu_rate, resets) in best.items():
        per_cpu = f"{cpu_rate:,.0f}" if workers == 1 else "-"
        print(f"| {backend} | {workers} | {rate:,.0f} | {per_cpu} | {resets} |")


if __name__ == "__main__":
    main()
