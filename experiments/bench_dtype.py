"""Benchmark of `agent.compute_dtype: auto`: does the probe's choice match the fastest compiled
update on this machine? Per model preset, the compiled steady-state seconds per update of
float32, bfloat16 and bfloat16 with the world model (agent.compute_world_model=true), and what
auto chose in each of `--probes` probes (f1exp/dreamer/dtype_probe.py) and how long they took.

    uv run python experiments/bench_dtype.py                  # cpu and size12m, 2 threads
    uv run python experiments/bench_dtype.py --presets cpu --threads 1 --repeats 9

Each setting is its own agent compiled at its first warm-up update (compile_after=0: the steady
state of a long run); the timed updates are interleaved (one of every setting per round) so
that load from other processes hits all alike; medians. auto runs the setting it chose, the same
compiled code, so its seconds per update are that setting's; `auto / best` is the ratio to the
fastest fixed setting (1.00: auto chose it). On a random 16 x 64 batch of the 108-beam scan.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections import Counter

from synthetic import random_batch  # experiments/synthetic.py

from f1exp.machine import load_average, machine_line

SETTINGS = {
    "float32": {"compute_dtype": "float32", "compute_world_model": False},
    "bfloat16": {"compute_dtype": "bfloat16", "compute_world_model": False},
    "bfloat16+world_model": {"compute_dtype": "bfloat16", "compute_world_model": True},
}


def parse_args() -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--presets", nargs="*", default=["cpu", "size12m"], help="conf/model presets")
    p.add_argument("--threads", type=int, default=2, help="torch threads (default: 2 = both cores)")
    p.add_argument("--probes", type=int, default=3, help="auto probes per preset")
    p.add_argument("--warmup", type=int, default=2, help="updates per setting before timing")
    p.add_argument("--repeats", type=int, default=7, help="timed rounds per preset")
    p.add_argument("--slow-repeats", type=int, default=3, help="timed rounds for size12m")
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

    from f1exp.config import compose, group_option
    from f1exp.dreamer import build_agent
    from f1exp.dreamer.dtype_probe import decide

    obs_space = gym.spaces.Dict(
        {
            "lidar": gym.spaces.Box(0.0, 1.0, (args.beams,), np.float32),
            "speed": gym.spaces.Box(-np.inf, np.inf, (1,), np.float32),
            "steering": gym.spaces.Box(-1.0, 1.0, (1,), np.float32),
            "prev_action": gym.spaces.Box(-1.0, 1.0, (2,), np.float32),
        }
    )
    act_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
    base = compose(["agent=dreamer", "encoder=mlp"])

    def agent(model, **settings):
        agent_cfg = OmegaConf.merge(base.agent, {"compile_after": 0, **settings})
        cfg = OmegaConf.merge(base, {"agent": agent_cfg, "model": model})
        torch.manual_seed(0)
        return build_agent(cfg, obs_space, act_space, "cpu")

    rows = []
    for preset in args.presets:
        model = group_option("model", preset)
        probed = agent(model)  # the defaults: compute_dtype and compute_world_model auto
        choices = [decide(probed) for _ in range(args.probes)]
        agents = {name: agent(model, **s) for name, s in SETTINGS.items()}
        batch = random_batch(obs_space, base.agent.replay.batch, base.agent.replay.length)
        first = {}
        for name, a in agents.items():  # the first update compiles
            start = time.perf_counter()
            for _ in range(args.warmup):
                a.train_step(batch)
            first[name] = time.perf_counter() - start
        seconds = {name: [] for name in agents}
        for _ in range(args.slow_repeats if preset == "size12m" else args.repeats):
            for name, a in agents.items():
                start = time.perf_counter()
                a.train_step(batch)
                seconds[name].append(time.perf_counter() - start)
        rows.append((preset, choices, first, seconds))

    print(
        f"{machine_line(load_before)}; torch {torch.__version__}, {torch.get_num_threads()} "
        f"threads, batch {base.agent.replay.batch} x {base.agent.replay.length}, compiled "
        f"updates (compile_after=0)"
    )
    head = f"{'preset':8s} {'setting':34s} {'s/update':>9s} {'min':>7s} {'n':>3s}"
    head += f" {'warm-up s':>10s}"
    print(head)
    print("-" * len(head))
    for preset, choices, first, seconds in rows:
        med = {name: statistics.median(s) for name, s in seconds.items()}
        for name, s in seconds.items():
            print(
                f"{preset:8s} {name:34s} {med[name]:>9.3f} {min(s):>7.3f} {len(s):>3d} "
                f"{first[name]:>10.1f}"
            )
        picks = Counter(c.candidate.name for c in choices)
        best = min(med.values())
        for name, n in picks.most_common():
            label = f"auto -> {name} ({n}/{len(choices)} probes)"
            print(f"{preset:8s} {label:34s} {med[name]:>9.3f}   auto / best {med[name] / best:.2f}")
        spent = [c.probe_seconds for c in choices]
        print(f"{preset:8s} probe seconds: median {statistics.median(spent):.1f}, "
              f"each {', '.join(f'{s:.1f}' for s in spent)}")  # fmt: skip
        for c in choices:
            print(f"{preset:8s}   {c.line()}")


if __name__ == "__main__":
    main()
