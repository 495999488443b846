"""The random replay batch the update benchmarks time (bench_train, bench_encoders, bench_peers):
observations uniform in [0, 1), actions in [-1, 1), rewards standard normal, and episode starts
and ends at the rates below (experiments/peers/sheeprl_driver.py draws sheeprl's at the same)."""

from __future__ import annotations

P_FIRST = 0.01  # chance a step starts an episode
P_TERMINAL = 0.005  # chance a step ends one


def random_batch(obs_space, batch: int, length: int, act_dim: int = 2, seed: int = 0) -> dict:
    import torch

    gen = torch.Generator().manual_seed(seed)
    shape = (batch, length)
    out = {k: torch.rand(*shape, *s.shape, generator=gen) for k, s in obs_space.spaces.items()}
    out["action"] = torch.rand(*shape, act_dim, generator=gen) * 2 - 1
    out["reward"] = torch.randn(*shape, generator=gen)
    out["is_first"] = torch.rand(*shape, generator=gen) < P_FIRST
    out["is_terminal"] = torch.rand(*shape, generator=gen) < P_TERMINAL
    return out
