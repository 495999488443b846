"""Benchmark of the DreamerV3 agent on CPU: full train_step rate, parameter counts and policy
latency per model preset, on a synthetic batch with the env's observation shapes.

    uv run python experiments/bench_train.py                   # cpu and size1m, 2 threads
    uv run python experiments/bench_train.py --presets cpu size1m size12m --threads 1
    uv run python experiments/bench_train.py --set deter=256 hidden=256 classes=16 units=256 \
        enc_units=256 dec_units=256     # the peers' "small" shape (about 2.6 M parameters)
    uv run python experiments/bench_train.py --agent-set compile=false   # eager updates

With agent.compile (the default) the agent compiles at its first warm-up update
(compile_after=0 here: the steady state of a long run), whose seconds the header reports.
Timings are medians (and minima) over `--repeats` updates after `--warmup` updates; the minimum
is the figure least disturbed by other processes on a shared machine. torch.set_num_threads is
called before any other torch work, so the thread pools really have that size.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from synthetic import random_batch  # experiments/synthetic.py

from f1exp.machine import load_average, machine_line

REPO = Path(__file__).resolve().parents[1]


def parse_args() -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument(
        "--presets",
        nargs="*",
        default=["cpu", "size1m"],
        help="conf/model presets to run (size12m is slow on CPU: few repeats)",
    )
    p.add_argument(
        "--set",
        nargs="*",
        default=[],
        metavar="KEY=VALUE",
        help="extra model shape as overrides of conf/model/cpu.yaml (named 'custom')",
    )
    p.add_argument(
        "--agent-set",
        nargs="*",
        default=[],
        metavar="KEY=VALUE",
        help="overrides of conf/agent/dreamer.yaml, e.g. compute_dtype=float32",
    )
    p.add_argument("--threads", type=int, default=2, help="torch threads (default: 2 = both cores)")
    p.add_argument("--warmup", type=int, default=2, help="updates before timing")
    p.add_argument("--repeats", type=int, default=7, help="timed updates per preset")
    p.add_argument("--slow-repeats", type=int, default=2, help="timed updates for size12m")
    p.add_argument("--policy-steps", type=int, default=500, help="timed policy steps per batch")
    p.add_argument(
        "--policy-batches",
        type=int,
        nargs="*",
        default=[1, 4, 16],
        help="policy batch sizes: 1 = one car (f1exp-drive), N = the trainer's N envs",
    )
    p.add_argument("--batch", type=int, default=16)
    p.add_argument("--length", type=int, default=64)
    p.add_argument("--beams", type=int, default=108, help="lidar observation size")
    return p.parse_args()


def main() -> None:
    args = parse_args()
    load_before = load_average()
    import torch  # noqa: E402  (threads first, before torch builds its pools)

    torch.set_num_threads(args.threads)
    import gymnasium as gym
    import numpy as np
    from omegaconf import OmegaConf

    sys.path.insert(0, str(REPO))
    from f1exp.dreamer import build_agent

    obs_space = gym.spaces.Dict(
        {
            "lidar": gym.spaces.Box(0.0, 1.0, (args.beams,), np.float32),
            "speed": gym.spaces.Box(-np.inf, np.inf, (1,), np.float32),
            "steering": gym.spaces.Box(-1.0, 1.0, (1,), np.float32),
            "prev_action": gym.spaces.Box(-1.0, 1.0, (2,), np.float32),
        }
    )
    act_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
    from f1exp.config import compose, group_option

    base = compose(["agent=dreamer", "encoder=mlp"])
    agent_cfg = OmegaConf.merge(
        base.agent, {"compile_after": 0}, OmegaConf.from_dotlist(args.agent_set)
    )
    if agent_cfg.compile and args.warmup < 1:
        raise SystemExit("--warmup must be >= 1 with agent.compile: the first update compiles")
    encoder_cfg = base.encoder
    models = {name: group_option("model", name) for name in args.presets}
    if args.set:
        models["custom"] = OmegaConf.merge(
            group_option("model", "cpu"), OmegaConf.from_dotlist(args.set)
        )

    B, T = args.batch, args.length
    batch = random_batch(obs_space, B, T)

    rows = []
    for name, model in models.items():
        # the whole composed config, so the agent's interpolations (${checkpoint}...) resolve
        cfg = OmegaConf.merge(base, {"agent": agent_cfg, "model": model, "encoder": encoder_cfg})
        torch.manual_seed(0)
        agent = build_agent(cfg, obs_space, act_space, "cpu")
        counts = agent.param_counts()
        repeats = args.slow_repeats if name == "size12m" else args.repeats
        for _ in range(args.warmup):
            agent.train_step(batch)
        times, cpu = [], []
        for _ in range(repeats):
            start, start_cpu = time.perf_counter(), time.process_time()
            agent.train_step(batch)
            times.append(time.perf_counter() - start)
            cpu.append(time.process_time() - start_cpu)
        times.sort()
        policy = {
            n: policy_latency(agent, obs_space, n, args.policy_steps) for n in args.policy_batches
        }
        med = times[len(times) // 2]
        rows.append(
            (
                float(np.median(cpu)),
                name,
                dict(model),
                counts,
                med,
                times[0],
                len(times),
                policy,
                agent.compile_seconds,
            )
        )

    print(
        f"{machine_line(load_before)}; "
        f"torch {torch.__version__}, {torch.get_num_threads()} threads, "
        f"compute_dtype {agent_cfg.compute_dtype}, compile {agent_cfg.compile} "
        f"(first update {', '.join(f'{r[1]} {r[-1]:.1f} s' for r in rows)}), batch {B} x {T}"
    )
    head = (
        f"{'preset':8s} {'deter/hid/cls/units':>20s} {'WM':>10s} {'actor':>9s} "
        f"{'critic':>9s} {'s/update':>9s} {'min':>7s} {'upd/s':>6s} {'cpu s':>6s} {'n':>3s}"
    )
    print(head)
    print("-" * len(head))
    for cpu_s, name, m, c, med, best, n, *_ in rows:
        shape = f"{m['deter']}/{m['hidden']}/{m['classes']}/{m['units']}"
        print(
            f"{name:8s} {shape:>20s} {c['world_model']:>10,} {c['actor']:>9,} "
            f"{c['critic']:>9,} {med:>9.3f} {best:>7.3f} {1 / med:>6.2f} {cpu_s:>6.3f} {n:>3d}"
        )
    print(
        "s/update: wall-clock median, min: fastest; cpu s: process CPU time per update (all "
        "threads; with --threads 1 the update's cost unaffected by waiting for a busy core)"
    )
    print(f"\npolicy step (agent.policy, eager, back to back, {args.policy_steps} timed calls)")
    head = f"{'preset':8s} {'batch':>5s} {'p50 ms':>7s} {'p99 ms':>7s} {'ms per env':>10s}"
    print(head)
    print("-" * len(head))
    for _cpu, name, *_, policy, _compile_s in rows:
        for batch, (p50, p99) in policy.items():
            print(f"{name:8s} {batch:>5d} {p50:>7.3f} {p99:>7.3f} {p50 / batch:>10.3f}")


def policy_latency(agent, obs_space, batch: int, steps: int) -> tuple[float, float]:
    """p50 and p99 in ms of one policy step for `batch` envs (explore=True, as in training)."""
    import numpy as np
    import torch

    state = agent.initial_state(batch)
    obs = {k: torch.rand(batch, *s.shape) for k, s in obs_space.spaces.items()}
    first = torch.zeros(batch, dtype=torch.bool)
    lat = []
    for i in range(steps + 20):  # 20 untimed warm-up calls
        start = time.perf_counter()
        _, state = agent.policy(obs, state, first, explore=True)
        if i >= 20:
            lat.append(time.perf_counter() - start)
    ms = np.array(lat) * 1e3
    return float(np.median(ms)), float(np.percentile(ms, 99))


if __name__ == "__main__":
    main()
