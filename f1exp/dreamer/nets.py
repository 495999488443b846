"""Building blocks: initialised linear layers, block-diagonal linear layers, norms, MLPs.

Initialisation follows the reference code (embodied/jax/nets.py `Initializer('trunc_normal')`):
weights ~ truncated normal on [-2, 2] scaled to std sqrt(1 / fan_in), biases zero, and an
`outscale` factor on the output layers of heads (0 for reward / value, 0.01 for the policy).
For block-diagonal kernels the reference counts the fan-in over all blocks (its `compute_fans`
multiplies by the block count); we do the same.
"""

from __future__ import annotations

import contextlib
import functools
from collections.abc import Iterable

import torch
import torch.nn.functional as F
from torch import nn

# Truncated normal on [-2, 2] has std 0.8796; this factor restores unit std (reference value).
TRUNC_NORMAL_STD_CORRECTION = 1.1368
TRUNC_NORMAL_BOUND = 2.0

ACTIVATIONS = {"silu": nn.SiLU, "gelu": nn.GELU, "relu": nn.ReLU, "elu": nn.ELU, "tanh": nn.Tanh}


def init_kernel_(weight: torch.Tensor, fan_in: int, outscale: float = 1.0) -> torch.Tensor:
    """In place: truncated normal with std outscale / sqrt(fan_in)."""
    with torch.no_grad():
        if outscale == 0.0:
            return weight.zero_()
        nn.init.trunc_normal_(weight, 0.0, 1.0, -TRUNC_NORMAL_BOUND, TRUNC_NORMAL_BOUND)
        weight.mul_(TRUNC_NORMAL_STD_CORRECTION * outscale / fan_in**0.5)
    return weight


class Linear(nn.Linear):
    """nn.Linear with the reference initialisation; `fan_in` overrides the counted fan-in."""

    def __init__(
        self,
        inp: int,
        out: int,
        outscale: float = 1.0,
        fan_in: int | None = None,
        bias: bool = True,
    ):
        super().__init__(inp, out, bias=bias)
        init_kernel_(self.weight, fan_in or inp, outscale)
        if self.bias is not None:
            nn.init.zeros_(self.bias)


class BlockLinear(nn.Module):
    """y = block-diagonal(W_1..W_g) x + b: `blocks` independent linear maps on equal slices.

    The block-diagonal GRU of the reference RSSM (rssm.py `_core`) keeps its deterministic state
    as `blocks` groups that only mix through the shared inputs, cutting the cost by `blocks`.
    """

    def __init__(
        self, inp: int, out: int, blocks: int, fan_in: int | None = None, bias: bool = True
    ):
        super().__init__()
        if inp % blocks or out % blocks:
            raise ValueError(f"BlockLinear sizes {inp} -> {out} not divisible by {blocks} blocks")
        self.blocks, self.inp, self.out = blocks, inp, out
        self.weight = nn.Parameter(torch.empty(blocks, inp // blocks, out // blocks))
        init_kernel_(self.weight, fan_in or inp)
        self.bias = nn.Parameter(torch.zeros(out)) if bias else None

    def grouped(self, x: torch.Tensor) -> torch.Tensor:
        """The block products of x (N, inp) WITHOUT the bias, block-major: (blocks, N, out/g).
        Callers that go on elementwise fold the bias and the layout change into their next op,
        instead of paying two copies of the output (bias broadcast, transpose)."""
        x = x.reshape(-1, self.blocks, self.inp // self.blocks).transpose(0, 1)
        return torch.bmm(x, self.weight.to(x.dtype))

    def grouped_bias(self) -> torch.Tensor | None:
        """The bias shaped (blocks, 1, out/blocks), to add to `grouped`'s output."""
        return None if self.bias is None else self.bias.view(self.blocks, 1, -1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        lead = x.shape[:-1]
        y = self.grouped(x)
        if self.bias is not None:
            y = y + self.grouped_bias().to(y.dtype)
        return y.transpose(0, 1).reshape(*lead, self.out)


# Tensors below this many elements are "small": there, dispatch rather than memory traffic is
# the cost, so one kernel beats a few cheaper passes (`tanh`, RMSNormFunction).
SMALL_NUMEL = 65536


def tanh(x: torch.Tensor) -> torch.Tensor:
    """tanh(x); on large tensors as 2 sigmoid(2x) - 1, since torch's CPU tanh kernel runs about
    6x slower than sigmoid. Small tensors (the sequential filter's) keep the single op, where
    dispatch rather than arithmetic is the cost."""
    if x.numel() < SMALL_NUMEL:
        return torch.tanh(x)
    return torch.sigmoid(2.0 * x) * 2.0 - 1.0


def activation_dtype(device_type: str = "cpu") -> torch.dtype:
    """The dtype activations flow in: the autocast dtype inside an autocast region, else float32.
    Keeping states and features in it avoids a cast before every matmul."""
    if torch.is_autocast_enabled(device_type):
        return torch.get_autocast_dtype(device_type)
    return torch.float32


# torch's fused RMSNorm forward kernel (returns the normalised output and 1 / rms); it has no CPU
# backward, and F.rms_norm's CPU backward is a slow composite, hence RMSNormFunction.
_FUSED_RMS_NORM = getattr(torch.ops.aten, "_fused_rms_norm", None)


class RMSNormFunction(torch.autograd.Function):
    """y = x / sqrt(mean(x^2) + eps) * w over the last axis, with a hand-written backward.

    Forward + backward measured 2.4x faster than F.rms_norm on (16384, 256) bfloat16 on CPU.
    Small inputs use torch's one-kernel forward; large ones a norm reduction and two passes,
    2.8x faster than that kernel on (15360, 256) bfloat16 (it is a composite there)."""

    @staticmethod
    def forward(ctx, x: torch.Tensor, weight: torch.Tensor, eps: float) -> torch.Tensor:
        if _FUSED_RMS_NORM is not None and x.numel() < SMALL_NUMEL:
            y, rinv = _FUSED_RMS_NORM(x, [x.shape[-1]], weight, eps)
            rinv = rinv.to(x.dtype)
        else:
            norm = torch.linalg.vector_norm(x, 2, -1, keepdim=True).float()
            rinv = torch.rsqrt(norm.square_().div_(x.shape[-1]).add_(eps)).to(x.dtype)
            y = (x * rinv).mul_(weight)
        ctx.save_for_backward(x, weight, rinv)
        return y

    @staticmethod
    def backward(ctx, grad: torch.Tensor):
        x, weight, rinv = ctx.saved_tensors
        xhat = x * rinv
        grad_w = (grad * xhat).sum(tuple(range(grad.dim() - 1)))
        grad_xhat = grad * weight
        dot = torch.linalg.vecdot(grad_xhat, xhat, dim=-1).unsqueeze(-1).div_(x.shape[-1])
        grad_x = torch.addcmul(grad_xhat, xhat, dot, value=-1.0).mul_(rinv)
        return grad_x, grad_w, None


class RMSNorm(nn.RMSNorm):
    """RMSNorm in its input's dtype (the learned scale is cast to it), so bfloat16 activations
    stay bfloat16, computed by RMSNormFunction."""

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        weight = self.weight.to(x.dtype)
        if x.numel() < SMALL_NUMEL and not torch.is_grad_enabled():
            # Acting (inference mode, one observation): F.rms_norm alone, without the autograd
            # Function's Python round trip; 10 us against 22 us for the aten kernel at (1, 256).
            return F.rms_norm(x, (x.shape[-1],), weight, self.eps)
        return RMSNormFunction.apply(x, weight, self.eps)


class LayerNorm(nn.LayerNorm):
    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return F.layer_norm(
            x, self.normalized_shape, self.weight.to(x.dtype), self.bias.to(x.dtype), self.eps
        )


def make_norm(kind: str, dim: int, eps: float) -> nn.Module:
    """RMSNorm (reference default 'rms') or LayerNorm ('layer'), both with a learned scale."""
    if kind == "rms":
        return RMSNorm(dim, eps=eps)
    if kind == "layer":
        return LayerNorm(dim, eps=eps)
    raise ValueError(f"unknown norm {kind!r} (config key agent.norm): use 'rms' or 'layer'")


def make_act(name: str) -> nn.Module:
    if name not in ACTIVATIONS:
        raise ValueError(
            f"unknown activation {name!r} (config key agent.act): {sorted(ACTIVATIONS)}"
        )
    return ACTIVATIONS[name]()


class MLP(nn.Sequential):
    """`layers` x (Linear, Norm, act), the reference's nets.MLP."""

    def __init__(self, inp: int, units: int, layers: int, norm: str, act: str, eps: float):
        mods: list[nn.Module] = []
        for i in range(layers):
            mods += [
                Linear(inp if i == 0 else units, units),
                make_norm(norm, units, eps),
                make_act(act),
            ]
        super().__init__(*mods)
        self.out_dim = units if layers else inp
        self._compiled = None

    def compile_training(self, enabled: bool) -> None:
        """torch.compile this MLP for the update (agent.compile): Linear -> Norm -> act and its
        backward become fused kernels around the matmuls. Batch sizes are symbolic (one graph
        for the update's many row counts); acting, without gradients, stays eager."""
        forward = functools.partial(nn.Sequential.forward, self)
        self._compiled = torch.compile(forward, dynamic=True) if enabled else None

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        if self._compiled is not None and torch.is_grad_enabled():
            return self._compiled(x)
        return super().forward(x)


@contextlib.contextmanager
def frozen(params: Iterable[nn.Parameter]):
    """The parameters take no gradient inside the block (gradient still flows through them to
    their inputs); those that required it do again after, also on an exception."""
    params = [p for p in params if p.requires_grad]
    for p in params:
        p.requires_grad_(False)
    try:
        yield
    finally:
        for p in params:
            p.requires_grad_(True)
