"""`agent.compute_dtype: auto`: time the update's two parts in each compute dtype, keep the faster.

bfloat16 matmuls are fast only where the CPU has AMX or AVX-512 BF16 (f1exp/machine.py); on any
other CPU every cast costs and nothing is gained, so there the choice is float32 without a probe
(the rule). Elsewhere the probe times, on copies of the agent's modules (its weights, optimiser
and random stream stay untouched), the two parts the two settings decide:

    world model   loss and backward on a (replay.batch, dtype_probe.length) random batch, in
                  float32 and in bfloat16 (agent.compute_world_model), timed as it runs
    actor-critic  imagination of dtype_probe.imag_length steps from the real replay.batch x
                  imag_last starts (filtered states, repeated), its losses and backward, in
                  float32 and in bfloat16 (agent.compute_dtype), timed by its heavy ops
                  (matmuls, weight casts) replayed alone (f1exp/dreamer/op_replay.py)

in interleaved rounds (a burst of load from other processes hits every candidate alike),
medians, scaled to the real sequence length and horizon; a candidate's estimate of one update is
the sum of its two parts. Training compiles the update (agent.compile_after), and the probe must
rank as the compiled update does, which an eager update does not: its thousands of small ops
cost more than the arithmetic at the cpu preset and hide bfloat16's gain in the actor-critic
(compiled 1.3-2x; eager within noise of float32), where compiled code fuses the elementwise work
and leaves the matmuls, hence the replay. The world model's bfloat16 is the other way round: it
adds casts and elementwise work outside the compiled loop bodies (losses over B x T outputs, the
loop's batched weight gradient) that a replay of its matmuls misses (it would take bfloat16 at
the cpu preset, 3-5 % slower compiled on Intel AMX), so it is timed as it runs; eager overhead
only pulls its two figures together, and a tie (`dtype_probe.margin`) keeps float32.
"""

from __future__ import annotations

import copy
import functools
import logging
import statistics
import time
from collections.abc import Callable

import torch

from .compute import (
    BFLOAT16,
    BFLOAT16_WM,
    FLOAT32,
    Candidate,
    ComputeChoice,
    candidates,
    machine_key,
)
from .op_replay import HeavyOps, replay_seconds
from .settings import Settings

log = logging.getLogger(__name__)

# The parts timed by their heavy ops replayed (f1exp/dreamer/op_replay.py), not as they run,
# where training compiles (agent.compile); an eager run's update is timed as it runs.
REPLAYED = ("actor_critic",)


def synthetic_batch(agent, batch: int, length: int, seed: int) -> dict[str, torch.Tensor]:
    """A replay batch of the agent's shapes: observations in [0, 1), actions in [-1, 1), normal
    rewards, one episode per sequence (the update's cost does not depend on the values)."""
    gen = torch.Generator().manual_seed(seed)
    shape = (batch, length)
    out = {k: torch.rand(*shape, *s.shape, generator=gen) for k, s in agent.obs_space.items()}
    out["action"] = torch.rand(*shape, agent.act_dim, generator=gen) * 2 - 1
    out["reward"] = torch.randn(*shape, generator=gen)
    out["is_first"] = torch.zeros(shape, dtype=torch.bool)
    out["is_first"][:, 0] = True
    out["is_terminal"] = torch.zeros(shape, dtype=torch.bool)
    return {k: v.to(agent.device) for k, v in out.items()}


class PartTimer:
    """Copies of the agent's world model and actor-critic, and the probe's batches."""

    def __init__(self, agent) -> None:
        cfg, p = agent.cfg, agent.cfg.dtype_probe
        self.device = agent.device
        self.wm, self.ac = copy.deepcopy(agent.wm), copy.deepcopy(agent.ac)
        self.ac.cfg = Settings({**cfg, "imag_length": int(p.imag_length)}, "agent")
        B, T = int(cfg.replay.batch), int(cfg.replay.length)
        K = min(int(cfg.imag_last) or T, T)  # imagination starts per sequence, as the update
        length = min(int(p.length), T)
        self.batch = synthetic_batch(agent, B, length, int(p.seed))
        self.ac_batch = synthetic_batch(agent, B, K, int(p.seed))  # its rewards and flags
        self.scale = {  # probe seconds -> seconds of the real update's part
            "world_model": T / length,
            "actor_critic": int(cfg.imag_length) / int(p.imag_length),
        }
        with torch.no_grad():  # the actor-critic's inputs: filtered states, B x K of them
            _, _, posterior = self.wm.loss(self.batch)
        steps = torch.arange(K, device=self.device) % length
        self.posterior = tuple(x[:, steps] for x in posterior)

    def autocast(self, dtype: str):
        low = dtype != "float32"
        return torch.autocast(self.device.type, dtype=torch.bfloat16, enabled=low)

    def world_model(self, dtype: str) -> None:
        with self.autocast(dtype):
            loss, _, _ = self.wm.loss(self.batch)
        loss.backward()
        self.wm.zero_grad(set_to_none=True)
        self.sync()

    def actor_critic(self, dtype: str) -> None:
        deter, stoch, feat = self.posterior
        feat = feat.detach().requires_grad_()  # the replayed-value loss's path into the filter
        with self.autocast(dtype):
            loss, _, _ = self.ac.loss(self.wm, deter, stoch, feat, self.ac_batch)
        loss.backward()
        self.ac.zero_grad(set_to_none=True)
        self.sync()

    def sync(self) -> None:
        if self.device.type == "cuda":  # a GPU has finished the work when the clock stops
            torch.cuda.synchronize(self.device)


def time_parts(agent, dtypes: dict[str, list[str]], warmup: int, repeats: int, seconds: float):
    """Seconds of each part (`dtypes`: part -> the dtypes to time it in) per real update: medians
    of at least `repeats` rounds, more while the rounds have taken less than `seconds` (a small
    model's parts are quick and noisy), every part and dtype once per round (interleaved),
    scaled to the real length and horizon. Each part's first run (untimed: it records the heavy
    ops where they are replayed, and warms up allocations and kernels) comes before, and
    `warmup` more untimed rounds. The world model is timed as it runs, the actor-critic by its
    heavy ops replayed where training compiles (the module's docstring says why)."""
    devices = [agent.device] if agent.device.type == "cuda" else []
    runs = {}  # (part, dtype) -> a function that does it once and returns its seconds
    with torch.random.fork_rng(devices=devices):  # the run's own random stream goes on unchanged
        timer = PartTimer(agent)
        weights = [*timer.wm.parameters(), *timer.ac.parameters()]
        for part, ds in dtypes.items():
            for d in ds:
                with HeavyOps(weights) as ops:
                    getattr(timer, part)(d)
                if part in REPLAYED and agent.cfg.compile:
                    runs[part, d] = functools.partial(replay_seconds, ops.counts, timer.sync)
                else:
                    runs[part, d] = functools.partial(timed, getattr(timer, part), d)
        for _ in range(warmup):
            for run in runs.values():
                run()
        times = {key: [] for key in runs}
        rounds, start = 0, time.perf_counter()
        while rounds < repeats or time.perf_counter() - start < seconds:
            for key, run in runs.items():
                times[key].append(run())
            rounds += 1
    out: dict[str, dict[str, float]] = {part: {} for part in dtypes}
    for (part, d), s in times.items():
        out[part][d] = statistics.median(s) * timer.scale[part]
    return out


def timed(fn: Callable[[str], None], dtype: str) -> float:
    start = time.perf_counter()
    fn(dtype)
    return time.perf_counter() - start


def estimates(parts: dict[str, dict[str, float]], options: list[Candidate]) -> dict[str, float]:
    """Seconds of one update per candidate: its world-model part plus its actor-critic part (a
    part not timed, the same in every candidate, counts 0)."""
    wm, ac = parts.get("world_model", {}), parts.get("actor_critic", {})
    return {
        c.name: wm.get(c.dtype if c.world_model else "float32", 0.0) + ac.get(c.dtype, 0.0)
        for c in options
    }


def pick(timings: dict[str, float], options: list[Candidate], margin: float) -> Candidate:
    """The fastest candidate, where a lower-precision one must beat the more precise one by
    `margin` (a fraction) to be taken: a tie, within the probe's noise, keeps the more precise.
    The world model's question (bfloat16 with or without it) is settled first."""
    low = [c for c in (BFLOAT16, BFLOAT16_WM) if c in options]
    if len(low) == 2:
        low = [BFLOAT16_WM if faster(timings, BFLOAT16_WM, BFLOAT16, margin) else BFLOAT16]
    if FLOAT32 not in options:
        return low[0]
    return low[0] if low and faster(timings, low[0], FLOAT32, margin) else FLOAT32


def faster(timings: dict[str, float], a: Candidate, b: Candidate, margin: float) -> bool:
    return timings[a.name] < timings[b.name] * (1.0 - margin)


def decide(agent) -> ComputeChoice:
    """What agent.compute_dtype and agent.compute_world_model resolve to on this machine."""
    from f1exp.machine import cpu_features

    cfg = agent.cfg
    options = candidates(cfg.compute_dtype, cfg.compute_world_model)
    machine = machine_key(agent.device)
    if len(options) == 1:
        c = options[0]
        return ComputeChoice(c.dtype, c.world_model, "config", "as configured", machine)
    cpu = cpu_features()
    if agent.device.type == "cpu" and not cpu.fast_bfloat16:
        c = FLOAT32 if FLOAT32 in options else BFLOAT16
        why = f"rule: {cpu.model} has no bfloat16 instructions ({cpu.kind}), no probe"
        return ComputeChoice(c.dtype, c.world_model, "rule", why, machine)
    p = cfg.dtype_probe
    wm_dtypes = sorted({c.dtype if c.world_model else "float32" for c in options})
    dtypes = {"world_model": wm_dtypes, "actor_critic": sorted({c.dtype for c in options})}
    start = time.perf_counter()
    differ = {part: ds for part, ds in dtypes.items() if len(ds) > 1}
    parts = time_parts(agent, differ, int(p.warmup), int(p.repeats), float(p.seconds))
    spent = time.perf_counter() - start
    timings = estimates(parts, options)
    c = pick(timings, options, float(p.margin))
    figures = ", ".join(f"{o.short} {timings[o.name]:.2f} s" for o in options)
    why = f"probe, s per update: {figures}; {spent:.1f} s on {machine}"
    return ComputeChoice(c.dtype, c.world_model, "probe", why, machine, timings, spent)
