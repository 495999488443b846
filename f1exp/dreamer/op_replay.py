"""The heavy ops of a computation, recorded once and timed replayed: what a compiled update costs.

torch.compile fuses the update's elementwise work into a few kernels and calls the matmuls and
convolutions as they are; run eagerly, the thousands of small ops cost more than the arithmetic
on small models, and hide what the compute dtype changes. So the dtype probe
(f1exp/dreamer/dtype_probe.py) records the ops a compiled graph cannot fuse away, with their
shapes, strides and dtypes, and times them alone on fresh tensors of the same layout: the
matmuls and convolutions (forward and backward) and the casts of weights (a compiled graph
casts its float32 weights to the compute dtype too; casts of activations fuse into neighbours).
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable, Iterable

import torch
from torch.utils._python_dispatch import TorchDispatchMode

aten = torch.ops.aten
HEAVY = {
    aten.mm.default,
    aten.addmm.default,
    aten.bmm.default,
    aten.baddbmm.default,
    aten.convolution.default,
    aten.convolution_backward.default,
}
CAST = aten._to_copy.default


class TensorSpec(tuple):
    """(shape, stride, dtype, device) of a recorded tensor argument."""

    def make(self) -> torch.Tensor:
        shape, stride, dtype, device = self
        # a constant: matmul speed does not depend on the values (denormals aside: none here)
        return torch.empty_strided(shape, stride, dtype=dtype, device=device).fill_(0.5)


def _spec(x):
    if isinstance(x, torch.Tensor):
        return TensorSpec((tuple(x.shape), tuple(x.stride()), x.dtype, str(x.device)))
    if isinstance(x, list | tuple):  # int lists as tuples: a signature is hashable
        return tuple(_spec(v) for v in x)
    return x


def _make(x):
    if isinstance(x, TensorSpec):
        return x.make()
    if isinstance(x, tuple):
        return tuple(_make(v) for v in x)
    return x


class HeavyOps(TorchDispatchMode):
    """Inside `with HeavyOps(weights) as ops:` every heavy op and every cast of one of
    `weights` is counted by its signature (op, argument layouts and values)."""

    def __init__(self, weights: Iterable[torch.Tensor]) -> None:
        super().__init__()
        self.weights = {w.data_ptr() for w in weights}
        self.counts: Counter = Counter()

    def __torch_dispatch__(self, func, types, args=(), kwargs=None):
        kwargs = kwargs or {}
        if func in HEAVY or (func is CAST and args[0].data_ptr() in self.weights):
            key = (
                func,
                _spec(tuple(args)),
                tuple(sorted((k, _spec(v)) for k, v in kwargs.items())),
            )
            self.counts[key] += 1
        return func(*args, **kwargs)


def replay_seconds(counts: Counter, sync: Callable[[], None] = lambda: None) -> float:
    """Seconds to run every recorded op as often as it was recorded, on fresh tensors (made
    before each op's clock starts)."""
    total = 0.0
    for (func, args, kwargs), n in counts.items():
        a, kw = _make(args), dict(_make(kwargs))
        sync()
        start = time.perf_counter()
        for _ in range(n):
            func(*a, **kw)
        sync()
        total += time.perf_counter() - start
    return total
