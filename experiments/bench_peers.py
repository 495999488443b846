"""Our DreamerV3 update against sheeprl's (the PyPI package, pinned below), side by side on CPU,
each side in its fastest configurations.

    uv run python experiments/bench_peers.py                    # XS, XS= and S, 2 threads
    uv run python experiments/bench_peers.py --sizes XS --repeats 1 --updates 2 --threads 1

Both sides do one full update (world model, then actor and critic in imagination) on a random
batch of 16 x 64 steps of the vector observations (a 108-beam scan and the speed) with a 2-D
continuous action. sheeprl runs in its own environment, created once with uv under
~/.cache/f1exp/peers/ (sheeprl and the torch version of this environment, from PyPI), as a
subprocess: experiments/peers/sheeprl_driver.py, which uses sheeprl's build_agent and train().

Sizes: sheeprl's algo presets XS and S against our model presets of about as many parameters
(the peers' small shape of bench_train.py's docstring on conf/model/cpu.yaml, and size12m), and
`XS=`: sheeprl's XS against ours in the same shape (every MLP one layer of 256 units, 32 x 32
latents, deter 256, one GRU block instead of 8), not only about as many parameters.

sheeprl runs in float32 (`fabric.precision=32-true`) and bfloat16 mixed precision (`bf16-mixed`),
each eager and with its own `algo.compile` (torch.compile of its losses); a setting that fails is
named with its error and left out. On a CPU without AMX or AVX-512 BF16 the bfloat16 rows of
both sides are left out unless `--precisions` asks for them (bfloat16 runs converted in software
there: many times float32's seconds, bench_dtype.py).
Ours runs at equal algorithmic work (agent.imag_last=0: imagination from every replayed state,
as sheeprl and the reference do) in float32 eager and compiled (agent.compile, the RSSM loop
bodies), bfloat16 compiled, bfloat16 with every MLP compiled too (agent.compile_mlps), the same
with the world model's update in bfloat16 too (agent.compute_world_model, as the reference
computes), and at our default (imag_last=32: only the last 32 of the 64 replayed states start an
imagined trajectory; agent.compute_dtype and compute_world_model as the default resolves them on
this machine). Each of our rows is divided into sheeprl's fastest row of the same precision (the
headline), and the float32 eager rows into each other. The first warm-up update of a compiled
setting compiles (from inductor's on-disk cache when an earlier run compiled the same shapes);
its seconds are the "compile s" column.

Work is counted, not assumed: each row's matmul FLOPs per update (forward and backward, torch's
FlopCounterMode; ours counted on an eager float32 copy of the row's agent, sheeprl's by its driver)
and the rate it ran at (GFLOP/s), against a 2048^3 float32 matmul's rate at the same thread count
(the machine line): the ceiling a matmul-bound update can approach. --no-flops skips the counts.

Repeats are interleaved (ours, sheeprl, sheeprl, ours, ...), each with --warmup untimed updates
and --updates timed ones; the table gives medians (and minima) over every timed update.
torch.set_num_threads(--threads) is called on both sides before any other torch work.
"""

from __future__ import annotations

import argparse
import importlib.metadata
import subprocess
import sys
import time
from pathlib import Path

from peers.client import Driver, peer_python  # experiments/peers/client.py
from synthetic import random_batch  # experiments/synthetic.py

from f1exp.machine import cpu_features, load_average, machine_line

REPO = Path(__file__).resolve().parents[1]
DRIVER = Path(__file__).resolve().parent / "peers" / "sheeprl_driver.py"
SHEEPRL = "0.8.4"
# Per size: our conf/model preset, its overrides, our agent / encoder overrides, and sheeprl's
# algo preset with its overrides. XS: the peers' small shape of bench_train.py's docstring.
PEERS_SMALL = "deter=256 hidden=256 classes=16 units=256 enc_units=256 dec_units=256".split()
# XS=: ours in sheeprl XS's shape: mlp_layers 1 everywhere (its encoder, decoder, heads, actor,
# critic, prior), 32 x 32 latents, a 256-unit GRU (one block: sheeprl's GRU is not blocked)
XS_SHAPE = "deter=256 hidden=256 stoch=32 classes=32 units=256 enc_units=256 dec_units=256 blocks=1"
ONE_LAYER = "rssm.imglayers=1 decoder.layers=1 actor.layers=1 critic.layers=1".split()
SIZES = {
    "XS": ("cpu", PEERS_SMALL, [], [], "XS"),
    "XS=": ("cpu", XS_SHAPE.split(), ONE_LAYER, ["layers=1"], "XS"),
    "S": ("size12m", [], [], [], "S"),
}
# Our agent settings: (label, precision, overrides of conf/agent/dreamer.yaml); precision None:
# as the default resolves it. Compiled ones compile at their first warm-up update
# (compile_after=0); the table reports that update's seconds.
EQUAL = ["imag_last=0"]  # equal algorithmic work: imagination from every replayed state
BF16 = ["compute_dtype=bfloat16", "compile_after=0"]
SETTINGS = [
    (
        "ours f32, eager",
        [*EQUAL, "compute_dtype=float32", "compile=false", "compile_mlps=false"],
    ),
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
    ("ours default", ["compile_after=0"]),  # imag_last=32, the default dtypes, compiled
]
# sheeprl's settings: (label, fabric.precision, algo.compile.enabled)
PEER_SETTINGS = [
    ("sheeprl f32, eager", "32-true", False),
    ("sheeprl f32, compiled", "32-true", True),
    ("sheeprl bf16-mixed, eager", "bf16-mixed", False),
    ("sheeprl bf16-mixed, compiled", "bf16-mixed", True),
]
PRECISION = {"32-true": "f32", "bf16-mixed": "bf16"}


def fixed_precision(sets: list[str]) -> str | None:
    """The precision one of our SETTINGS fixes (None: 'ours default', as auto resolves it)."""
    if "compute_dtype=bfloat16" in sets:
        return "bf16"
    return "f32" if "compute_dtype=float32" in sets else None


def precisions(asked: list[str] | None) -> tuple[list[str], str]:
    """The precisions to time and why (--precisions, else by this CPU's instruction sets)."""
    if asked is not None:
        return asked, "asked for (--precisions)"
    cpu = cpu_features()
    if cpu.fast_bfloat16:
        return ["f32", "bf16"], f"{cpu.kind}: hardware bfloat16"
    return ["f32"], f"{cpu.kind}: no bfloat16 instructions, bf16 rows left out (--precisions)"


def parse_args() -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--sizes", nargs="*", default=list(SIZES), choices=list(SIZES))
    p.add_argument("--threads", type=int, default=2, help="torch threads, both sides")
    p.add_argument(
        "--peer-compile",
        nargs="*",
        default=["XS", "XS="],
        choices=list(SIZES),
        help="sizes at which sheeprl also runs compiled (a cold compile of its XS update took\n"
        "13 CPU minutes here; the inductor cache under /tmp serves later runs)",
    )
    p.add_argument(
        "--precisions",
        nargs="+",
        choices=["f32", "bf16"],
        default=None,
        help="the precisions to time, both sides (default: f32 and bf16 on a CPU with AMX or\n"
        "AVX-512 BF16, f32 alone elsewhere: without them bfloat16 runs converted in software,\n"
        "an update many times slower than float32's, see bench_dtype.py)",
    )
    p.add_argument("--repeats", type=int, default=3, help="interleaved repeats per size")
    p.add_argument("--updates", type=int, default=3, help="timed updates per repeat and side")
    p.add_argument("--warmup", type=int, default=2, help="untimed updates before each repeat's")
    p.add_argument("--batch", type=int, default=16)
    p.add_argument("--length", type=int, default=64)
    p.add_argument("--beams", type=int, default=108, help="lidar observation size")
    p.add_argument(
        "--no-flops", action="store_true", help="skip counting each side's FLOPs per update"
    )
    return p.parse_args()


def sheeprl_python() -> Path:
    """The interpreter of the sheeprl environment, created (once) with sheeprl and our torch."""
    want = {
        "sheeprl": SHEEPRL,
        "torch": importlib.metadata.version("torch"),  # the one uv.lock pins (uv sync --locked)
        "python": f"{sys.version_info.major}.{sys.version_info.minor}",
    }

    def install(pip: list[str]) -> None:
        subprocess.run([*pip, f"sheeprl=={want['sheeprl']}", f"torch=={want['torch']}"], check=True)

    return peer_python(f"sheeprl-{SHEEPRL}", want, install)


class Sheeprl(Driver):
    """The driver subprocess for one size and setting: its description, then timings."""

    def __init__(self, python: Path, size: str, setting: tuple, args: argparse.Namespace):
        _, precision, compiled = setting
        argv = ["--size", size, "--threads", str(args.threads), "--precision", precision]
        argv += ["--compile"] if compiled else []
        for flag in ("batch", "length", "beams"):
            argv += [f"--{flag}", str(getattr(args, flag))]
        super().__init__(python, DRIVER, argv, env={"OMP_NUM_THREADS": str(args.threads)})

    def time(self, warmup: int, updates: int) -> list[float]:
        return self.ask({"warmup": warmup, "updates": updates})["seconds"]

    def flops(self) -> int:
        """One update's matmul FLOPs (the driver counts them with torch's FlopCounterMode)."""
        return int(self.ask({"flops": True})["flops"])


# Our settings that change how an update computes, not what: left out when counting its FLOPs.
HOW = ("compile", "compile_after", "compile_mlps", "compute_dtype", "compute_world_model")


def count_flops(update) -> int:
    """The matmul FLOPs (matmuls, convolutions: what torch's FlopCounterMode counts) of one
    call of `update`, forward and backward: the work, whatever dtype or compiler runs it."""
    from torch.utils.flop_counter import FlopCounterMode

    with FlopCounterMode(display=False) as counter:
        update()
    return int(counter.get_total_flops())


def matmul_rate(threads: int, n: int = 2048, repeats: int = 5) -> float:
    """GFLOP/s of an n x n x n float32 matmul at this thread count (median of `repeats` after a
    warm-up): the ceiling a matmul-bound float32 update can approach on this machine."""
    import numpy as np
    import torch

    a, b = torch.randn(n, n), torch.randn(n, n)
    a @ b
    seconds = []
    for _ in range(repeats):
        start = time.perf_counter()
        a @ b
        seconds.append(time.perf_counter() - start)
    return 2 * n**3 / float(np.median(seconds)) / 1e9


def precision_of(agent) -> str:
    """What our agent computes its imagination in, as the table labels it (auto decided here,
    as the trainer does at start)."""
    return "bf16" if agent.resolve_compute().dtype == "bfloat16" else "f32"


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

    timed, why_timed = precisions(args.precisions)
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

    # (size, label) -> seconds / parameter counts / precision / compile seconds; failures: label ->
    # why a sheeprl setting did not run
    results, counts, precision, compile_seconds, failures = {}, {}, {}, {}, {}
    peer_info, flops, work = {}, {}, {}  # flops: (size, label) -> FLOPs; work: cached counts
    ceiling = matmul_rate(args.threads)
    for size in args.sizes:
        preset, shape, agent_sets, encoder_sets, peer_size = SIZES[size]
        model = OmegaConf.merge(group_option("model", preset), OmegaConf.from_dotlist(shape))
        agents = {}
        for label, sets in SETTINGS:
            if fixed_precision(sets) not in (None, *timed):
                failures[size, label] = f"not timed: {why_timed}"
                continue
            parts = {
                "agent": OmegaConf.from_dotlist([*agent_sets, *sets]),
                "encoder": OmegaConf.from_dotlist(encoder_sets),
                "model": model,
            }
            cfg = OmegaConf.merge(base, parts)  # the whole root
            what = tuple(x for x in sets if x.split("=")[0] not in HOW)
            if (size, what) not in work and not args.no_flops:  # eager float32: the same work
                how = ["compile=false", "compute_dtype=float32", "compute_world_model=false"]
                counted = OmegaConf.merge(cfg, {"agent": OmegaConf.from_dotlist(how)})
                counter = build_agent(counted, obs_space, act_space, "cpu")
                counter.train_step(batch)  # the first update's one-off work left out
                work[size, what] = count_flops(lambda a=counter: a.train_step(batch))
                del counter
            flops[size, label] = work.get((size, what))
            torch.manual_seed(0)
            agents[label] = build_agent(cfg, obs_space, act_space, "cpu")
            results[size, label] = []
            counts[size, label] = agents[label].param_counts()
            precision[size, label] = precision_of(agents[label])
        peers = {}
        for setting in PEER_SETTINGS:
            label = setting[0]
            if PRECISION[setting[1]] not in timed:
                failures[size, label] = f"not timed: {why_timed}"
                continue
            if setting[2] and size not in args.peer_compile:
                failures[size, label] = "not asked for (--peer-compile)"
                continue
            try:
                peers[label] = Sheeprl(python, peer_size, setting, args)
            except RuntimeError as err:
                failures[size, label] = str(err).strip().splitlines()[-1]
                continue
            peer_info[size] = peers[label].info
            if (size, "sheeprl") not in work and not args.no_flops:  # its settings: same work
                work[size, "sheeprl"] = peers[label].flops()
            flops[size, label] = work.get((size, "sheeprl"))
            results[size, label] = []
            counts[size, label] = peers[label].info["params"]
            precision[size, label] = PRECISION[setting[1]]
        for r in range(args.repeats):
            order = ["ours", "sheeprl"] if r % 2 == 0 else ["sheeprl", "ours"]
            for side in order:
                for label, peer in list(peers.items() if side == "sheeprl" else []):
                    try:
                        results[size, label] += peer.time(args.warmup, args.updates)
                    except RuntimeError as err:  # e.g. its compiled update failed
                        failures[size, label] = str(err).strip().splitlines()[-1]
                        del peers[label], results[size, label]
                for label, agent in agents.items() if side == "ours" else []:
                    results[size, label] += time_ours(agent)
            print(f"{size}: repeat {r + 1}/{args.repeats} done", file=sys.stderr)
        for peer in peers.values():
            peer.close()
        for label, agent in agents.items():
            compile_seconds[size, label] = agent.compile_seconds
        del agents

    print(
        f"{machine_line(load_before)}; "
        f"{args.threads} threads each side, batch {B} x {T}, {args.repeats} interleaved repeats x "
        f"({args.warmup} warm-up + {args.updates} timed updates); float32 matmul 2048^3 at "
        f"{args.threads} threads: {ceiling:.1f} GFLOP/s"
    )
    info = next(iter(peer_info.values()), {})
    overrides = " ".join(o for o in info.get("overrides", []) if not o.startswith(("algo=", "fab")))
    print(
        f"ours: torch {torch.__version__}, conf agent=dreamer encoder=mlp (keys lidar, speed), "
        f"agent.compute_dtype {base.agent.compute_dtype} and compute_world_model "
        f"{base.agent.compute_world_model} by default (each row sets its own but 'ours default'); "
        f"sheeprl {info.get('sheeprl')}: torch {info.get('torch')}, config.yaml + {overrides} + "
        "algo=dreamer_v3_<size> fabric.precision=<row> algo.compile.enabled=<row>; each update = "
        "target-critic EMA (sheeprl's main loop, done in the driver) + train()"
    )
    head = (
        f"{'size':4s} {'side':29s} {'prec':4s} {'WM':>10s} {'actor':>9s} {'critic':>9s} "
        f"{'total':>10s} {'s/update':>9s} {'min':>7s} {'n':>3s} {'x peer best':>11s} "
        f"{'compile s':>9s} {'GFLOP':>6s} {'GFLOP/s':>7s}"
    )
    print(head)
    print("-" * len(head))
    for size in args.sizes:
        medians = {label: float(np.median(s)) for (z, label), s in results.items() if z == size}
        best = {}  # precision -> sheeprl's fastest row of it
        for label, med in medians.items():
            prec = precision[size, label]
            if label.startswith("sheeprl") and med < medians.get(best.get(prec), np.inf):
                best[prec] = label
        labels = [label for label, _ in SETTINGS] + [s[0] for s in PEER_SETTINGS]
        for label in (x for x in labels if x in medians):
            c, s, prec = counts[size, label], results[size, label], precision[size, label]
            ratio = ""
            if not label.startswith("sheeprl") and prec in best:
                ratio = f"{medians[best[prec]] / medians[label]:.2f}"
            compiled = compile_seconds.get((size, label))
            work_done = flops.get((size, label))
            gflop = f"{work_done / 1e9:.0f}" if work_done else ""
            rate = f"{work_done / 1e9 / medians[label]:.1f}" if work_done else ""
            print(
                f"{size:4s} {label:29s} {prec:4s} {c['world_model']:>10,} {c['actor']:>9,} "
                f"{c['critic']:>9,} {sum(c.values()):>10,} {medians[label]:>9.3f} {min(s):>7.3f} "
                f"{len(s):>3d} {ratio:>11s} {f'{compiled:.1f}' if compiled else '':>9s} "
                f"{gflop:>6s} {rate:>7s}"
            )
        preset, shape, agent_sets, encoder_sets, peer_size = SIZES[size]
        ours = " ".join(
            [f"model={preset}", *shape, *agent_sets, *(f"encoder.{e}" for e in encoder_sets)]
        )
        print(f"     ours: {ours}; sheeprl: algo=dreamer_v3_{peer_size}")
        for prec, label in best.items():
            print(f"     sheeprl's fastest {prec}: {label}, {medians[label]:.3f} s")
        eager = ("ours f32, eager", "sheeprl f32, eager")
        if all(e in medians for e in eager):
            ratio = medians[eager[1]] / medians[eager[0]]
            print(f"     float32 eager against float32 eager: {ratio:.2f}x")
        for (z, label), why in failures.items():
            if z == size:
                print(f"     {label}: not run: {why}")
    print(
        "s/update: wall-clock median over every timed update, min: fastest; x peer best: "
        "sheeprl's fastest median of the same precision over ours; parameters: the trained ones "
        "(the target / slow critic not counted); ours default: imag_last=32, imagination from "
        "the last 32 of the 64 replayed states (half the actor-critic work); GFLOP: one update's "
        "matmul work, forward and backward (torch's FlopCounterMode, counted eagerly in float32: "
        "dtype and compiler change how, not what), GFLOP/s: that over the median, against the "
        "matmul line above"
    )


if __name__ == "__main__":
    main()
