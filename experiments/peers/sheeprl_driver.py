"""sheeprl's DreamerV3 update on a synthetic batch, timed: the peer side of bench_peers.py.

Runs inside the isolated sheeprl environment that bench_peers.py creates (it imports sheeprl, not
f1exp). It composes sheeprl's own config, builds the agent with sheeprl's build_agent, prints one
JSON line describing it, then answers each JSON request read from stdin,
{"warmup": W, "updates": N}, with one JSON line {"seconds": [...], "cpu_seconds": [...]}: W
untimed updates, then N timed ones. Every update is the target-critic EMA step that sheeprl 0.8.4
does in its main loop (outside train()), then sheeprl's train(): one world-model and one
actor-critic update. Nothing but those JSON lines goes to stdout.

    python sheeprl_driver.py --size XS --threads 2 < requests.jsonl
    python sheeprl_driver.py --size XS --precision bf16-mixed --compile < requests.jsonl

`--precision` is Lightning Fabric's (`32-true`, `bf16-mixed`: the modules' forward under
bfloat16 autocast, float32 weights); `--compile` is sheeprl's own `algo.compile.enabled` (its
world-model, imagination, actor and critic losses through torch.compile, in torch.compile's
default mode: `reduce-overhead` is CUDA graphs, which a CPU does not have). `--set KEY=VALUE`
passes more overrides of sheeprl's config (bench_peers.py matches model shapes with them).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

# The rates of episode starts and ends of our side's batch (a plain file, no f1exp import)
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from synthetic import P_FIRST, P_TERMINAL  # noqa: E402  (experiments/synthetic.py)


def parse_args() -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--size", default="XS", help="sheeprl's algo preset: dreamer_v3_<size>")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--batch", type=int, default=16)
    p.add_argument("--length", type=int, default=64)
    p.add_argument("--beams", type=int, default=108)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--precision", default="32-true", help="fabric.precision: 32-true | bf16-mixed")
    p.add_argument("--compile", action="store_true", help="algo.compile.enabled (default mode)")
    p.add_argument("--set", nargs="*", default=[], help="more overrides of sheeprl's config")
    return p.parse_args()


def overrides(args: argparse.Namespace) -> list[str]:
    """What is composed on top of sheeprl's config.yaml: its DreamerV3 experiment at the size,
    with vector keys only (exp=dreamer_v3 sets cnn_keys to [rgb]) and no logging or metrics."""
    keys = "[lidar,speed]"
    return [
        "exp=dreamer_v3",
        f"algo=dreamer_v3_{args.size}",
        "algo.cnn_keys.encoder=[]",
        "algo.cnn_keys.decoder=[]",
        f"algo.mlp_keys.encoder={keys}",
        f"algo.mlp_keys.decoder={keys}",
        f"algo.per_rank_batch_size={args.batch}",
        f"algo.per_rank_sequence_length={args.length}",
        "fabric.accelerator=cpu",
        "metric.log_level=0",
        f"num_threads={args.threads}",
        f"seed={args.seed}",
        f"fabric.precision={args.precision}",
        f"algo.compile.enabled={args.compile}",
        "algo.compile.mode=null",
        *args.set,
    ]


def main() -> None:
    args = parse_args()
    out, sys.stdout = sys.stdout, sys.stderr  # the libraries' prints must not mix with the JSON
    os.environ["OMP_NUM_THREADS"] = str(args.threads)
    import torch  # noqa: E402  (threads first, before torch builds its pools)

    torch.set_num_threads(args.threads)
    import gymnasium as gym
    import hydra
    import numpy as np
    import sheeprl
    from hydra import compose, initialize_config_module
    from omegaconf import OmegaConf
    from sheeprl.algos.dreamer_v3.agent import build_agent
    from sheeprl.algos.dreamer_v3.dreamer_v3 import train
    from sheeprl.algos.dreamer_v3.utils import Moments
    from sheeprl.utils.metric import MetricAggregator
    from sheeprl.utils.timer import timer
    from sheeprl.utils.utils import dotdict
    from torch.distributions import Distribution

    composed = overrides(args)
    with initialize_config_module("sheeprl.configs", version_base="1.3"):
        cfg = compose("config", overrides=composed)
    cfg = dotdict(OmegaConf.to_container(cfg, resolve=True, throw_on_missing=True))

    # What sheeprl's run_algorithm sets before an algorithm's main (cli.py); log_level 0 turns
    # the metrics and timers off.
    torch.set_float32_matmul_precision(cfg.float32_matmul_precision)
    Distribution.set_default_validate_args(cfg.distribution.validate_args)
    MetricAggregator.disabled = True
    timer.disabled = True
    fabric = hydra.utils.instantiate(cfg.fabric, _convert_="all")
    fabric.seed_everything(cfg.seed)

    obs_space = gym.spaces.Dict(
        {
            "lidar": gym.spaces.Box(0.0, 1.0, (args.beams,), np.float32),
            "speed": gym.spaces.Box(-np.inf, np.inf, (1,), np.float32),
        }
    )
    actions_dim = (2,)  # steering, speed: continuous in [-1, 1]
    world_model, actor, critic, target_critic, _player = build_agent(
        fabric, actions_dim, True, cfg, obs_space
    )
    algo = cfg.algo
    parts = ((algo.world_model, world_model), (algo.actor, actor), (algo.critic, critic))
    optimizers = [
        hydra.utils.instantiate(node.optimizer, params=module.parameters(), _convert_="all")
        for node, module in parts
    ]
    optimizers = fabric.setup_optimizers(*optimizers)
    m = algo.actor.moments
    moments = Moments(m.decay, m.max, m.percentile.low, m.percentile.high)

    T, B = args.length, args.batch
    gen = torch.Generator().manual_seed(args.seed)
    data = {k: torch.rand(T, B, *s.shape, generator=gen) for k, s in obs_space.spaces.items()}
    data["actions"] = torch.rand(T, B, 2, generator=gen) * 2 - 1
    data["rewards"] = torch.randn(T, B, 1, generator=gen)
    data["is_first"] = (torch.rand(T, B, 1, generator=gen) < P_FIRST).float()
    data["terminated"] = (torch.rand(T, B, 1, generator=gen) < P_TERMINAL).float()
    data["truncated"] = torch.zeros(T, B, 1)

    steps = 0

    def update() -> None:
        nonlocal steps
        # The target critic's EMA, as sheeprl's main loop does it before each train(): a copy at
        # the first gradient step, then tau towards the critic every update_freq steps.
        if steps % algo.critic.per_rank_target_network_update_freq == 0:
            tau = 1.0 if steps == 0 else algo.critic.tau
            pairs = zip(target_critic.parameters(), critic.parameters(), strict=True)
            with torch.no_grad():
                for target, source in pairs:
                    target.lerp_(source, tau)
        train(
            fabric,
            world_model,
            actor,
            critic,
            target_critic,
            *optimizers,
            data,
            None,
            cfg,
            True,
            actions_dim,
            moments,
        )  # fmt: skip  (train() sets data["is_first"][0] to 1: the same batch every time)
        steps += 1

    def count(module: torch.nn.Module) -> int:
        return sum(p.numel() for p in module.parameters() if p.requires_grad)

    def reply(obj: dict) -> None:
        out.write(json.dumps(obj) + "\n")
        out.flush()

    reply(
        {
            "sheeprl": sheeprl.__version__,
            "torch": torch.__version__,
            "threads": torch.get_num_threads(),
            "precision": cfg.fabric.precision,
            "compile": cfg.algo.compile.enabled,
            "overrides": composed,
            "params": {
                "world_model": count(world_model),
                "actor": count(actor),
                "critic": count(critic),
            },
        }
    )
    for line in sys.stdin:
        request = json.loads(line)
        if request.get("flops"):  # one update's matmul FLOPs, counted by torch's dispatcher
            from torch.utils.flop_counter import FlopCounterMode

            with FlopCounterMode(display=False) as counter:
                update()
            reply({"flops": counter.get_total_flops()})
            continue
        for _ in range(request["warmup"]):
            update()
        seconds, cpu = [], []
        for _ in range(request["updates"]):
            start, start_cpu = time.perf_counter(), time.process_time()
            update()
            seconds.append(time.perf_counter() - start)
            cpu.append(time.process_time() - start_cpu)
        reply({"seconds": seconds, "cpu_seconds": cpu})


if __name__ == "__main__":
    main()
