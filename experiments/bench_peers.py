"""Our DreamerV3 update against sheeprl's (the PyPI package, pinned below), side by side on CPU.

    uv run python experiments/bench_peers.py                    # XS and S, 2 threads
    uv run python experiments/bench_peers.py --sizes XS --repeats 1 --updates 2 --threads 1

Both sides do one full update (world model, then actor and critic in imagination) on a random
batch of 16 x 64 steps of the vector observations (a 108-beam scan and the speed) with a 2-D
continuous action. sheeprl runs in its own environment, created once with uv under
~/.cache/f1exp/peers/ (sheeprl and the torch version of this environment, from PyPI), as a
subprocess: experiments/peers/sheeprl_driver.py, which uses sheeprl's build_agent and train().

Sizes: sheeprl's algo presets XS and S against our model presets of about as many parameters:
the peers' small shape of bench_train.py's docstring on conf/model/cpu.yaml, and size12m. Ours
runs at equal algorithmic work (agent.imag_last=0: imagination from every replayed state, as
sheeprl and the reference do) in float32 eager and compiled (agent.compile, the RSSM loop bodies),
bfloat16 compiled, bfloat16 with every MLP compiled too (agent.compile_mlps), the same with the
world model's update in bfloat16 too (agent.compute_world_model, as the reference computes), and
at our default (imag_last=32: only the last 32 of the 64 replayed states start an imagined
trajectory; bfloat16, compiled with the MLPs, world model in float32). The first warm-up update
of a compiled setting compiles (from inductor's on-disk cache when an earlier run compiled the
same shapes); its seconds are the "compile s" column.

Repeats are interleaved (ours, sheeprl, sheeprl, ours, ...), each with --warmup untimed updates
and --updates timed ones; the table gives medians (and minima) over every timed update and the
ratio of sheeprl's median to ours. torch.set_num_threads(--threads) is called on both sides
before any other torch work.
"""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from synthetic import random_batch  # experiments/synthetic.py

from f1exp.machine import load_average, machine_line

REPO = Path(__file__).resolve().parents[1]
DRIVER = Path(__file__).resolve().parent / "peers" / "sheeprl_driver.py"
SHEEPRL = "0.8.4"
# Our model presets per sheeprl size: (conf/model preset, overrides of it).
# XS: the peers' small shape of bench_train.py's docstring.
PEERS_SMALL = "deter=256 hidden=256 classes=16 units=256 enc_units=256 dec_units=256".split()
OURS = {"XS": ("cpu", PEERS_SMALL), "S": ("size12m", [])}
# Our agent settings: (label, overrides of conf/agent/dreamer.yaml). Compiled ones compile at
# their first warm-up update (compile_after=0); the table reports that update's seconds.
EQUAL = ["imag_last=0"]  # equal algorithmic work: imagination from every replayed state
BF16 = ["compute_dtype=bfloat16", "compile_after=0"]
SETTINGS = [
    ("ours f32, eager", [*EQUAL, "compute_dtype=float32", "compile=false", "compile_mlps=false"]),
    (
        "ours f32, compiled",
        [*EQUAL, "compute_dtype=float32", "compile_after=0", "compile_mlps=false"],
    ),
    ("ours bf16, compiled", [*EQUAL, *BF16, "compile_mlps=false", "compute_world_model=false"]),
    (
        "ours bf16, compiled + MLPs",
        [*EQUAL, *BF16, "compile_mlps=true", "compute_world_model=false"],
    ),
    ("ours bf16 + world model", [*EQUAL, *BF16, "compile_mlps=true", "compute_world_model=true"]),
    ("ours default", ["compile_after=0"]),  # imag_last=32, bfloat16, compiled
]


def parse_args() -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--sizes", nargs="*", default=list(OURS), choices=list(OURS))
    p.add_argument("--threads", type=int, default=2, help="torch threads, both sides")
    p.add_argument("--repeats", type=int, default=3, help="interleaved repeats per size")
    p.add_argument("--updates", type=int, default=5, help="timed updates per repeat and side")
    p.add_argument("--warmup", type=int, default=2, help="untimed updates before each repeat's")
    p.add_argument("--batch", type=int, default=16)
    p.add_argument("--length", type=int, default=64)
    p.add_argument("--beams", type=int, default=108, help="lidar observation size")
    return p.parse_args()


def sheeprl_python() -> Path:
    """The interpreter of the sheeprl environment, created (once) with sheeprl and our torch."""
    want = {
        "sheeprl": SHEEPRL,
        "torch": importlib.metadata.version("torch"),  # the one uv.lock pins (uv sync --locked)
        "python": f"{sys.version_info.major}.{sys.version_info.minor}",
    }
    cache = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
    root = cache / "f1exp" / "peers" / f"sheeprl-{SHEEPRL}"
    stamp = root / "f1exp-installed.json"
    python = root / "bin" / "python"
    if stamp.exists() and json.loads(stamp.read_text()) == want:
        return python
    print(f"creating the sheeprl environment in {root} ...", file=sys.stderr)
    venv = ["uv", "venv", "--clear", "-q", "--python", want["python"], str(root)]
    subprocess.run(venv, check=True)
    packages = [f"sheeprl=={want['sheeprl']}", f"torch=={want['torch']}"]
    subprocess.run(["uv", "pip", "install", "-q", "--python", str(python), *packages], check=True)
    stamp.write_text(json.dumps(want))
    return python


class Sheeprl:
    """The driver subprocess for one size: its description, then timings on request."""

    def __init__(self, python: Path, size: str, args: argparse.Namespace):
        self.log = tempfile.TemporaryFile("w+")  # its stderr, shown if it fails
        cmd = [str(python), str(DRIVER), "--size", size, "--threads", str(args.threads)]
        for flag in ("batch", "length", "beams"):
            cmd += [f"--{flag}", str(getattr(args, flag))]
        env = dict(os.environ, OMP_NUM_THREADS=str(args.threads))
        env.pop("VIRTUAL_ENV", None)
        self.proc = subprocess.Popen(
            cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self.log, text=True, env=env
        )
        self.info = self._read()

    def _read(self) -> dict:
        line = self.proc.stdout.readline()
        if not line:
            self.proc.wait()
            self.log.seek(0)
            tail = self.log.read()[-3000:]
            raise RuntimeError(f"sheeprl driver exited ({self.proc.returncode}):\n{tail}")
        return json.loads(line)

    def time(self, warmup: int, updates: int) -> list[float]:
        self.proc.stdin.write(json.dumps({"warmup": warmup, "updates": updates}) + "\n")
        self.proc.stdin.flush()
        return self._read()["seconds"]

    def close(self) -> None:
        self.proc.stdin.close()
        self.proc.wait()
        self.log.close()


def main() -> None:
    args = parse_args()
    import torch  # noqa: E402  (threads first, before torch builds its pools)

    torch.set_num_threads(args.threads)
    import gymnasium as gym
    import numpy as np
    from omegaconf import OmegaConf

    sys.path.insert(0, str(REPO))
    from f1exp.config import compose, group_option
    from f1exp.dreamer import build_agent

    python = sheeprl_python()
    load_before = load_average()
    obs_space = gym.spaces.Dict(
        {
            "lidar": gym.spaces.Box(0.0, 1.0, (args.beams,), np.float32),
            "speed": gym.spaces.Box(-np.inf, np.inf, (1,), np.float32),
        }
    )
    act_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
    base = compose(["agent=dreamer", "encoder=mlp"])
    B, T = args.batch, args.length
    batch = random_batch(obs_space, B, T)

    def time_ours(agent) -> list[float]:
        for _ in range(args.warmup):
            agent.train_step(batch)
        seconds = []
        for _ in range(args.updates):
            start = time.perf_counter()
            agent.train_step(batch)
            seconds.append(time.perf_counter() - start)
        return seconds

    results, peers, ours_params = {}, {}, {}  # (size, label) -> seconds; size -> info / counts
    compile_seconds = {}  # (size, label) -> seconds of the update that compiled
    for size in args.sizes:
        preset, shape = OURS[size]
        model = OmegaConf.merge(group_option("model", preset), OmegaConf.from_dotlist(shape))
        agents = {}
        for label, sets in SETTINGS:
            agent_sets = OmegaConf.from_dotlist(sets)
            cfg = OmegaConf.merge(base, {"agent": agent_sets, "model": model})  # the whole root
            torch.manual_seed(0)
            agents[label] = build_agent(cfg, obs_space, act_space, "cpu")
            results[size, label] = []
        ours_params[size] = (preset, shape, agents[SETTINGS[0][0]].param_counts())
        peer = Sheeprl(python, size, args)
        peers[size] = peer.info
        results[size, "sheeprl"] = []
        for r in range(args.repeats):
            order = ["ours", "sheeprl"] if r % 2 == 0 else ["sheeprl", "ours"]
            for side in order:
                if side == "sheeprl":
                    results[size, "sheeprl"] += peer.time(args.warmup, args.updates)
                    continue
                for label, agent in agents.items():
                    results[size, label] += time_ours(agent)
            print(f"{size}: repeat {r + 1}/{args.repeats} done", file=sys.stderr)
        peer.close()
        for label, agent in agents.items():
            compile_seconds[size, label] = agent.compile_seconds
        del agents

    info = next(iter(peers.values()))
    print(
        f"{machine_line(load_before)}; "
        f"{args.threads} threads each side, batch {B} x {T}, {args.repeats} interleaved repeats x "
        f"({args.warmup} warm-up + {args.updates} timed updates)"
    )
    print(
        f"ours: torch {torch.__version__}, conf agent=dreamer encoder=mlp (keys lidar, speed), "
        f"agent.compile {base.agent.compile} (default; per setting below); "
        f"sheeprl {info['sheeprl']}: torch {info['torch']}, fabric precision {info['precision']}, "
        f"compile {info['compile']}, "
        f"config.yaml + {' '.join(o for o in info['overrides'] if not o.startswith('algo='))} "
        "+ algo=dreamer_v3_<size>; each update = target-critic EMA (sheeprl's main loop, done in "
        "the driver) + train()"
    )
    head = (
        f"{'size':4s} {'side':27s} {'WM':>10s} {'actor':>9s} {'critic':>9s} {'total':>10s} "
        f"{'s/update':>9s} {'min':>7s} {'n':>3s} {'sheeprl/ours':>12s} {'compile s':>9s}"
    )
    print(head)
    print("-" * len(head))
    for size in args.sizes:
        preset, shape, ours_counts = ours_params[size]
        peer_counts = peers[size]["params"]
        peer_med = float(np.median(results[size, "sheeprl"]))
        rows = [(label, ours_counts) for label, _ in SETTINGS] + [("sheeprl", peer_counts)]
        for label, c in rows:
            s = results[size, label]
            med = float(np.median(s))
            ratio = "" if label == "sheeprl" else f"{peer_med / med:.2f}"
            compiled = compile_seconds.get((size, label))
            print(
                f"{size:4s} {label:27s} {c['world_model']:>10,} {c['actor']:>9,} "
                f"{c['critic']:>9,} {sum(c.values()):>10,} {med:>9.3f} {min(s):>7.3f} "
                f"{len(s):>3d} {ratio:>12s} {f'{compiled:.1f}' if compiled else '':>9s}"
            )
        print(f"     ours: model={' '.join([preset, *shape])}; sheeprl: algo=dreamer_v3_{size}")
    print(
        "s/update: wall-clock median over every timed update, min: fastest; parameters: the "
        "trained ones (the target / slow critic not counted); ours default: imag_last=32, "
        "imagination from the last 32 of the 64 replayed states (half the actor-critic work)"
    )


if __name__ == "__main__":
    main()
