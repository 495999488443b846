"""Value transforms of DreamerV3 (Hafner et al. 2023, eq. 9-11): symlog / symexp and twohot.

`TwoHot` follows the current reference code (danijar/dreamerv3, embodied/jax/heads.py and outs.py):
the bins themselves are symexp-spaced in raw value space, bins = symexp(linspace(-lim, lim, n)),
targets are raw values (no symlog of the target) and the two weights interpolate linearly in raw
space. The paper instead twohot-encodes symlog(target) over linearly spaced bins; the code is what
we follow.
"""

from __future__ import annotations

import torch


def symlog(x: torch.Tensor) -> torch.Tensor:
    """sign(x) ln(|x| + 1): squashes large magnitudes, identity-like near zero (eq. 9)."""
    return torch.sign(x) * torch.log1p(torch.abs(x))


def symexp(x: torch.Tensor) -> torch.Tensor:
    """sign(x) (exp(|x|) - 1), the inverse of symlog."""
    return torch.sign(x) * torch.expm1(torch.abs(x))


class TwoHot:
    """Categorical over `bins` symexp-spaced values with a twohot cross-entropy loss.

    `bins` must be odd so that the middle bin is exactly zero; the bins are built from one half and
    its mirror image, so they are exactly symmetric and a uniform distribution predicts exactly 0
    (with the symmetric sum in `mean`, as the reference does, instead of a left-to-right sum whose
    rounding errors would not cancel).
    """

    def __init__(self, bins: int, limit: float, device: torch.device | str = "cpu"):
        if bins < 3 or bins % 2 != 1:
            raise ValueError(f"twohot bins must be an odd number >= 3, got {bins}")
        half = symexp(torch.linspace(-limit, 0.0, (bins - 1) // 2 + 1, dtype=torch.float64))
        values = torch.cat([half, -half[:-1].flip(0)]).to(torch.float32)
        self.bins = values.to(device)
        self.mid = (bins - 1) // 2
        # Positive half (without 0) for the symmetric expectation.
        self.upper = self.bins[self.mid + 1 :].contiguous()

    def to(self, device: torch.device | str) -> TwoHot:
        self.bins = self.bins.to(device)
        self.upper = self.upper.to(device)
        return self

    def encode(self, target: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Indices (below, above) and the weight on `below` of each target; above gets 1 - weight.

        Targets beyond the outermost bins put all their weight on the nearest outer bin.
        """
        n = self.bins.numel()
        above = torch.bucketize(target, self.bins, right=True)  # first bin > target
        below = (above - 1).clamp(0, n - 1)
        above = above.clamp(0, n - 1)
        lo, hi = self.bins[below], self.bins[above]
        equal = below == above
        span = torch.where(equal, torch.ones_like(lo), hi - lo)
        weight_below = torch.where(equal, torch.ones_like(lo), (hi - target) / span)
        return below, above, weight_below

    def loss(
        self, logits: torch.Tensor, *targets: torch.Tensor, scales: tuple[float, ...] | None = None
    ) -> torch.Tensor:
        """Cross-entropy -sum_i twohot(target)_i log softmax(logits)_i, shape of the target.
        Several targets for the same logits give the sum of their losses times `scales`."""
        scales = scales or (1.0,) * len(targets)
        if len(scales) != len(targets):
            raise ValueError(f"{len(targets)} twohot targets but {len(scales)} scales")
        encoded = [self.encode(t.detach().contiguous()) for t in targets]
        return TwoHotCrossEntropy.apply(logits, encoded, tuple(scales))

    def mean(self, logits: torch.Tensor) -> torch.Tensor:
        """Expected value sum_i softmax(logits)_i bins_i, summed symmetrically around zero."""
        probs = torch.softmax(logits, -1, dtype=torch.float32)
        pos = probs[..., self.mid + 1 :]
        neg = probs[..., : self.mid].flip(-1)
        return (pos - neg) @ self.upper


class TwoHotCrossEntropy(torch.autograd.Function):
    """sum_k s_k (logsumexp(l) - w_k l[below_k] - (1 - w_k) l[above_k]), with the gradient
    sum_k s_k (softmax(l) - twohot_k) written out: one softmax pass and two scatters per target
    instead of a materialised log-softmax, four gathers and their zero-filled backward buffers."""

    @staticmethod
    def forward(ctx, logits, encoded, scales):
        x = logits.float()
        lse = torch.logsumexp(x, -1)
        total = torch.zeros_like(lse)
        for (below, above, w), s in zip(encoded, scales, strict=True):
            picked = torch.lerp(
                x.gather(-1, above.unsqueeze(-1)),
                x.gather(-1, below.unsqueeze(-1)),
                w.unsqueeze(-1),
            ).squeeze(-1)
            total += s * (lse - picked)
        ctx.save_for_backward(x, lse)
        ctx.encoded, ctx.scales, ctx.dtype = encoded, scales, logits.dtype
        return total

    @staticmethod
    def backward(ctx, grad):
        x, lse = ctx.saved_tensors
        grad = grad.float()
        out = torch.exp(x - lse.unsqueeze(-1)).mul_((sum(ctx.scales) * grad).unsqueeze(-1))
        for (below, above, w), s in zip(ctx.encoded, ctx.scales, strict=True):
            out.scatter_add_(-1, below.unsqueeze(-1), (-s * grad * w).unsqueeze(-1))
            out.scatter_add_(-1, above.unsqueeze(-1), (-s * grad * (1 - w)).unsqueeze(-1))
        return out.to(ctx.dtype), None, None
