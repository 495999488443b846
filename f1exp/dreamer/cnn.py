"""Convolution stacks of the image encoders and decoders (DreamerV3 CNN, Hafner et al. 2023).

Encoder: `len(mults)` stages of (stride-2 convolution, norm over channels, SiLU) with
`depth x mult` channels, then flatten; the paper's CNN doubles its depth per stage (mults
1, 2, 4, 8, kernel 4, stride 2; the current reference code keeps kernel 5 with max-pooling and
mults 2, 3, 4, 4). Decoder: a linear layer to the coarsest stage, then transposed stride-2
convolutions in reverse order, the last one to the image channels, cropped to the image size.
The same code serves 2-D images and 1-D signals (`len(shape)` of the input's spatial axes).

Normalisation is over the channel axis at every position, as the reference (channels-last)
does: x / sqrt(mean_c x^2 + eps) * w for RMSNorm; LayerNorm also centres and adds a bias.
"""

from __future__ import annotations

import math

import torch
from torch import nn

from .nets import Linear, init_kernel_, make_act

CONV = {1: nn.Conv1d, 2: nn.Conv2d}
CONV_TRANSPOSE = {1: nn.ConvTranspose1d, 2: nn.ConvTranspose2d}


class ChannelNorm(nn.Module):
    """RMSNorm ('rms') or LayerNorm ('layer') over axis 1 of (N, C, *spatial)."""

    def __init__(self, kind: str, channels: int, eps: float):
        super().__init__()
        if kind not in ("rms", "layer"):
            raise ValueError(f"unknown norm {kind!r} (config key agent.norm): use 'rms' or 'layer'")
        self.kind, self.eps = kind, eps
        self.weight = nn.Parameter(torch.ones(channels))
        self.bias = nn.Parameter(torch.zeros(channels)) if kind == "layer" else None

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        view = (1, -1) + (1,) * (x.dim() - 2)
        if self.kind == "layer":
            x = x - x.mean(1, keepdim=True)
        x = x * torch.rsqrt(x.square().mean(1, keepdim=True) + self.eps)
        x = x * self.weight.view(view)
        return x + self.bias.view(view) if self.bias is not None else x


def _check_stack(mults, kernel: int, stride: int, where: str) -> None:
    if not mults or any(m < 1 for m in mults):
        raise ValueError(f"{where}.mults must be a non-empty list of positive ints, got {mults}")
    if stride < 1 or kernel < stride:
        raise ValueError(f"{where}: need kernel >= stride >= 1, got kernel {kernel}, {stride}")


def conv_out(size: int, kernel: int, stride: int) -> int:
    """Output length of a convolution with padding (kernel - 1) // 2 (torch's formula)."""
    pad = (kernel - 1) // 2
    return (size + 2 * pad - kernel) // stride + 1


class ConvStack(nn.Module):
    """(N, C, *spatial) -> (N, out_dim): strided conv stages, then flatten."""

    def __init__(
        self,
        in_shape: tuple[int, ...],
        depth: int,
        mults: list[int],
        kernel: int,
        stride: int,
        norm: str,
        act: str,
        eps: float,
    ):
        super().__init__()
        _check_stack(mults, kernel, stride, "encoder.cnn")
        if depth < 1:
            raise ValueError(f"encoder.cnn.depth (model.cnn_depth) must be >= 1, got {depth}")
        dims = len(in_shape) - 1
        if dims not in CONV:
            raise ValueError(f"ConvStack takes 1-D or 2-D inputs (C, *spatial), got {in_shape}")
        self.depth, self.mults, self.kernel, self.stride = depth, list(mults), kernel, stride
        channels, spatial = in_shape[0], list(in_shape[1:])
        layers: list[nn.Module] = []
        for mult in mults:
            conv = CONV[dims](channels, depth * mult, kernel, stride, padding=(kernel - 1) // 2)
            init_kernel_(conv.weight, channels * kernel**dims)
            nn.init.zeros_(conv.bias)
            channels = depth * mult
            spatial = [conv_out(s, kernel, stride) for s in spatial]
            if min(spatial) < 1:
                raise ValueError(
                    f"encoder.cnn: {len(mults)} stages of stride {stride} shrink the input "
                    f"{tuple(in_shape[1:])} to nothing; use fewer mults"
                )
            layers += [conv, ChannelNorm(norm, channels, eps), make_act(act)]
        self.net = nn.Sequential(*layers)
        self.out_shape = (channels, *spatial)
        self.out_dim = channels * math.prod(spatial)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.net(x).flatten(1)


class ConvTransposeStack(nn.Module):
    """(N, F) -> (N, *out_shape): the mirror of ConvStack, from features to an image (or a
    1-D signal). Each transposed stage multiplies the size by `stride` exactly, so the coarsest
    stage starts at ceil(size / stride^stages) and the result is cropped to `out_shape`."""

    def __init__(
        self,
        feat_dim: int,
        out_shape: tuple[int, ...],
        depth: int,
        mults: list[int],
        kernel: int,
        stride: int,
        norm: str,
        act: str,
        eps: float,
        outscale: float,
    ):
        super().__init__()
        _check_stack(mults, kernel, stride, "encoder.cnn")
        dims = len(out_shape) - 1
        pad = (kernel - 1) // 2
        # Transposed output: (n - 1) stride - 2 pad + kernel + extra; extra makes it n x stride.
        extra = stride - kernel + 2 * pad
        if not 0 <= extra < stride:
            raise ValueError(
                f"encoder.cnn: kernel {kernel} with stride {stride} cannot be mirrored by an "
                f"exact transposed convolution; use stride 2 with kernel 4 or 5"
            )
        self.out_shape = tuple(out_shape)
        stages = len(mults)
        self.start = [math.ceil(s / stride**stages) for s in out_shape[1:]]
        widths = [depth * m for m in reversed(mults)]
        self.start_channels = widths[0]
        self.inp = Linear(feat_dim, widths[0] * math.prod(self.start))
        layers: list[nn.Module] = [ChannelNorm(norm, widths[0], eps), make_act(act)]
        outs = widths[1:] + [out_shape[0]]
        for i, (cin, cout) in enumerate(zip(widths, outs, strict=True)):
            last = i == stages - 1
            conv = CONV_TRANSPOSE[dims](cin, cout, kernel, stride, pad, output_padding=extra)
            # The fan-in of a transposed convolution: input channels times taps per output.
            taps = math.ceil(kernel / stride) ** dims
            init_kernel_(conv.weight, cin * taps, outscale if last else 1.0)
            nn.init.zeros_(conv.bias)
            layers.append(conv)
            if not last:
                layers += [ChannelNorm(norm, cout, eps), make_act(act)]
        self.net = nn.Sequential(*layers)

    def forward(self, feat: torch.Tensor) -> torch.Tensor:
        x = self.inp(feat).view(feat.shape[0], self.start_channels, *self.start)
        x = self.net(x)
        crop = tuple(slice(0, s) for s in self.out_shape[1:])
        return x[(slice(None), slice(None), *crop)]
