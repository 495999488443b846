"""The weights' gradient of a recurrent loop in one batched pass (same sum, fewer passes).

Autograd through a T-step loop takes each weight's gradient once per step. For the world
model's filter that is T matmuls with an inner dimension of B = 16 rows, each writing a
weight-sized result that is then added to a running sum: memory-bound work, about half of the
filter's forward + backward at size12m (0.91 s against 0.45 s with the weights frozen, measured
on one loaded thread; the whole update gains 1.04x on a quiet machine: README Results, update
cost).

`LoopWeightGrad` runs the loop with the step's weights frozen instead, so the loop's backward
computes the gradients of the states and inputs alone. It records each step's inputs (their
values) and, as the backward passes through, the gradient of each step's outputs; the weights'
gradient is then, by the chain rule,

    dL/dW = sum_t (d out_t / dW |inputs_t)^T  dL/d out_t

which one backward of the step run once on all T steps' inputs stacked (T*B rows) computes.
That pass runs in the backward of `start`, an identity on the loop's initial state: every step
depends on it through the recurrence, so autograd reaches it after every step's backward.

Use (RSSM.observe): `state = lwg.start(state)` before the loop, the loop inside
`with lwg.frozen():`, and per step `lwg.record(t, inputs)`, the step, `outputs = lwg.tap(t,
outputs)`. The step must
treat rows independently and be deterministic given its inputs (noise passed in), as
RSSM.filter_step is.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import torch
from torch import nn

from .nets import frozen


class LoopWeightGrad:
    def __init__(
        self, step: Callable[..., tuple[torch.Tensor, ...]], weights: Sequence[nn.Parameter]
    ):
        self.step = step
        self.weights = [w for w in weights if w.requires_grad]
        # The recompute runs inside the backward, outside the loop's autocast region: it enters
        # the same one, so that it computes the step the loop ran (same dtype, same values).
        device = self.weights[0].device.type if self.weights else "cpu"
        self.autocast = torch.autocast(
            device, torch.get_autocast_dtype(device), torch.is_autocast_enabled(device)
        )
        self.inputs: dict[int, tuple[torch.Tensor, ...]] = {}
        self.out_grads: dict[int, tuple[torch.Tensor, ...]] = {}

    def start(self, state: torch.Tensor) -> torch.Tensor:
        """The loop's initial state, through a node whose backward adds the weights' gradient."""
        return _Start.apply(self, state, *self.weights)

    def frozen(self):
        """The weights take no gradient inside the block (restored after)."""
        return frozen(self.weights)

    def record(self, t: int, inputs: Sequence[torch.Tensor]) -> None:
        self.inputs[t] = tuple(x.detach() for x in inputs)

    def tap(self, t: int, outputs: Sequence[torch.Tensor]) -> tuple[torch.Tensor, ...]:
        """Identity on step t's outputs; its backward keeps their gradient."""
        return _Tap.apply(self, t, *outputs)

    def weight_grads(self) -> list[torch.Tensor | None]:
        """sum_t (d out_t / dW)^T g_t over the steps whose output gradients arrived."""
        steps = sorted(self.out_grads)
        if not steps:
            return [None] * len(self.weights)
        inputs = [torch.cat(col) for col in zip(*(self.inputs[t] for t in steps), strict=True)]
        grads = [torch.cat(col) for col in zip(*(self.out_grads[t] for t in steps), strict=True)]
        self.out_grads = {}  # a second backward (retain_graph) records afresh
        with torch.enable_grad(), self.autocast:
            outputs = self.step(*inputs)
            return list(torch.autograd.grad(outputs, self.weights, grads, allow_unused=True))


class _Start(torch.autograd.Function):
    @staticmethod
    def forward(ctx, lwg: LoopWeightGrad, state: torch.Tensor, *weights: torch.Tensor):
        ctx.lwg = lwg
        return state.view_as(state)

    @staticmethod
    def backward(ctx, grad_state: torch.Tensor):
        return None, grad_state, *ctx.lwg.weight_grads()


class _Tap(torch.autograd.Function):
    @staticmethod
    def forward(ctx, lwg: LoopWeightGrad, t: int, *outputs: torch.Tensor):
        ctx.lwg, ctx.t = lwg, t
        return tuple(x.view_as(x) for x in outputs)

    @staticmethod
    def backward(ctx, *grads: torch.Tensor):
        ctx.lwg.out_grads[ctx.t] = grads
        return None, None, *grads
