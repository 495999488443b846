"""Benchmark of the observation encoders (encoder=mlp | cnn_polar | cnn_bev | conv1d) on CPU:
per encoder, the raster alone, the encoder's forward + backward on a (batch x length) batch of
observations, and a whole train_step, with parameter counts and token widths.

    uv run python experiments/bench_encoders.py                     # cpu preset, 2 threads
    uv run python experiments/bench_encoders.py --model size12m --threads 1 --train-repeats 2
    uv run python experiments/bench_encoders.py --decoder image     # CNNs reconstruct the image
    uv run python experiments/bench_encoders.py --set encoder.image.bins=32

The configs are the composed ones (conf/, with env.lidar of conf/env/default.yaml), so the
geometry and sizes are what f1exp-train would build. Timings are medians (and minima) over
`--repeats` (`--train-repeats` for train_step) after `--warmup` calls, on synthetic scans.
torch.set_num_threads is called before any other torch work.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from synthetic import random_batch  # experiments/synthetic.py

from f1exp.machine import load_average, machine_line

REPO = Path(__file__).resolve().parents[1]
ENCODERS = ["mlp", "cnn_polar", "cnn_bev", "conv1d"]


def parse_args() -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--encoders", nargs="*", default=ENCODERS, help="conf/encoder options")
    p.add_argument("--model", default="cpu", help="conf/model preset")
    p.add_argument(
        "--decoder",
        choices=["scan", "image"],
        default="scan",
        help="encoder/decoder option of the image encoders (mlp always decodes the scan)",
    )
    p.add_argument(
        "--set", nargs="*", default=[], metavar="KEY=VALUE", help="extra config overrides"
    )
    p.add_argument("--threads", type=int, default=2, help="torch threads (default: 2 = both cores)")
    p.add_argument("--warmup", type=int, default=2, help="calls before timing")
    p.add_argument("--repeats", type=int, default=7, help="timed raster / encoder calls")
    p.add_argument("--train-repeats", type=int, default=5, help="timed train_steps")
    p.add_argument("--batch", type=int, default=16)
    p.add_argument("--length", type=int, default=64)
    return p.parse_args()


def timed(fn, warmup: int, repeats: int) -> tuple[float, float]:
    """(median, min) wall-clock seconds of fn() over `repeats` calls after `warmup` calls."""
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    times.sort()
    return times[len(times) // 2], times[0]


def measure(name: str, args: argparse.Namespace, torch, act_space) -> tuple:
    """One encoder's row: name, token width, encoder and agent parameters, timings."""
    from f1exp.config import compose
    from f1exp.dreamer import build_agent
    from f1exp.sensors.observation import ObservationContract

    B, T = args.batch, args.length
    overrides = [f"encoder={name}", f"model={args.model}", *args.set]
    if name != "mlp":
        overrides.append(f"encoder/decoder={args.decoder}")
    cfg = compose(overrides)
    space = ObservationContract.from_env(cfg.env).observation_space()
    batch = random_batch(space, B, T)
    torch.manual_seed(0)
    agent = build_agent(cfg, space, act_space, "cpu")
    encoder = agent.wm.encoder
    flat = {k: batch[k].reshape(B * T, -1) for k in encoder.keys}
    raster = getattr(encoder, "raster", None)
    raster_t = None
    if raster is not None:
        raster_t = timed(lambda: raster(flat["lidar"]), args.warmup, args.repeats)
    weights = torch.randn(B * T, encoder.out_dim, generator=torch.Generator().manual_seed(1))

    def encoder_step():
        encoder.zero_grad(set_to_none=True)
        (encoder(flat) * weights).sum().backward()

    enc_t = timed(encoder_step, args.warmup, args.repeats)
    encoder.zero_grad(set_to_none=True)
    train_t = timed(lambda: agent.train_step(batch), args.warmup, args.train_repeats)
    enc_params = sum(p.numel() for p in encoder.parameters())
    return name, encoder.out_dim, enc_params, agent.param_counts(), raster_t, enc_t, train_t


def main() -> None:
    args = parse_args()
    load_before = load_average()
    import torch  # noqa: E402  (threads first, before torch builds its pools)

    torch.set_num_threads(args.threads)
    import gymnasium as gym
    import numpy as np

    sys.path.insert(0, str(REPO))
    act_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
    rows = [measure(name, args, torch, act_space) for name in args.encoders]
    B, T = args.batch, args.length

    print(
        f"{machine_line(load_before)}; "
        f"torch {torch.__version__}, {torch.get_num_threads()} threads, model {args.model}, "
        f"decoder {args.decoder}, batch {B} x {T}, warmup {args.warmup}, repeats "
        f"{args.repeats} (train_step {args.train_repeats})"
    )
    head = (
        f"{'encoder':10s} {'tokens':>7s} {'enc params':>11s} {'WM params':>11s} {'total':>11s} "
        f"{'raster ms':>10s} {'enc f+b ms':>11s} {'min':>8s} {'s/update':>9s} {'min':>7s}"
    )
    print(head)
    print("-" * len(head))
    for name, tokens, enc_params, c, raster_t, enc_t, train_t in rows:
        raster_ms = f"{raster_t[0] * 1e3:10.2f}" if raster_t is not None else f"{'-':>10s}"
        print(
            f"{name:10s} {tokens:>7d} {enc_params:>11,} {c['world_model']:>11,} "
            f"{sum(c.values()):>11,} {raster_ms} {enc_t[0] * 1e3:>11.1f} {enc_t[1] * 1e3:>8.1f} "
            f"{train_t[0]:>9.3f} {train_t[1]:>7.3f}"
        )
    print(
        "raster: scans -> images (no grad); enc f+b: encoder forward + backward of a random "
        "projection of its tokens; s/update: whole train_step (world model + actor-critic); "
        "medians, min = fastest"
    )


if __name__ == "__main__":
    main()
