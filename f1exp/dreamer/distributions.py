"""The distributions DreamerV3 needs, as plain tensor functions (no distribution objects in the
hot loops, which would cost Python dispatch per step).

- Categorical latents (32 variables x `classes`): 1 % uniform mix over the softmax (paper sec. 4,
  "unimix"), one-hot samples with straight-through gradients (Bengio et al. 2013).
- Bounded normal policy for continuous actions (reference code heads.py `bounded_normal`):
  mean = tanh(m), std = (maxstd - minstd) sigmoid(s + 2) + minstd. The sample itself is an
  unbounded Normal; the reference clips only when the action is sent to the env.
- Bernoulli continue flag from a logit.
"""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F

# Shift inside the policy's std sigmoid, reference heads.py: sigmoid(x + 2) starts std near its max.
STD_SHIFT = 2.0


def softmax(logits: torch.Tensor) -> torch.Tensor:
    """Softmax over a short last axis, in float32. Written out because torch.softmax on CPU is
    several times slower than these three ops when the axis has only a few classes."""
    logits = logits.float()
    e = torch.exp(logits - logits.amax(-1, keepdim=True))
    return e / e.sum(-1, keepdim=True)


def unimix_probs(logits: torch.Tensor, unimix: float) -> torch.Tensor:
    """(1 - unimix) softmax(logits) + unimix / classes over the last axis."""
    return torch.add(unimix / logits.shape[-1], softmax(logits), alpha=1.0 - unimix)


def sample_onehot(probs: torch.Tensor, uniform: torch.Tensor | None = None) -> torch.Tensor:
    """One-hot sample of each categorical with straight-through gradient to `probs`.

    Inverse-CDF sampling: the first class whose cumulative probability reaches a uniform number
    (one per variable, shape probs.shape[:-1]; drawn here if not given). Cheaper than
    torch.multinomial for many small categoricals.
    """
    with torch.no_grad():
        if uniform is None:
            uniform = torch.rand(probs.shape[:-1], device=probs.device)
        cdf = probs.cumsum(-1)
        index = (cdf < uniform.unsqueeze(-1)).sum(-1, keepdim=True).clamp_max_(probs.shape[-1] - 1)
        shift = torch.zeros_like(probs).scatter_(-1, index, 1.0).sub_(probs)
    return probs + shift  # value: the one-hot; gradient: identity to probs


def mode_onehot(probs: torch.Tensor) -> torch.Tensor:
    """One-hot of the most likely class of each categorical (no gradient)."""
    return torch.zeros_like(probs).scatter_(-1, probs.argmax(-1, keepdim=True), 1.0)


def categorical_kl(p: torch.Tensor, q: torch.Tensor) -> torch.Tensor:
    """KL(p || q) of independent categoricals (..., vars, classes), summed over vars and classes."""
    return (p * (torch.log(p) - torch.log(q))).sum((-2, -1))


def categorical_entropy(p: torch.Tensor) -> torch.Tensor:
    """Entropy of independent categoricals (..., vars, classes), summed over the variables."""
    return -(p * torch.log(p)).sum((-2, -1))


def bounded_normal(raw: torch.Tensor, minstd: float, maxstd: float):
    """Split the policy head's output (..., 2 A) into (mean, std), each (..., A)."""
    mean, std = raw.float().chunk(2, -1)
    std = (maxstd - minstd) * torch.sigmoid(std + STD_SHIFT) + minstd
    return torch.tanh(mean), std


def normal_logp(x: torch.Tensor, mean: torch.Tensor, std: torch.Tensor) -> torch.Tensor:
    """log N(x; mean, std), summed over the last (action) axis."""
    z = (x - mean) / std
    return (-0.5 * z.square() - torch.log(std) - 0.5 * math.log(2 * math.pi)).sum(-1)


def normal_entropy(std: torch.Tensor) -> torch.Tensor:
    """Differential entropy 0.5 ln(2 pi e std^2) summed over the last (action) axis."""
    return (torch.log(std) + 0.5 * math.log(2 * math.pi * math.e)).sum(-1)


def binary_nll(logit: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """-log p(target) of a Bernoulli with this logit, for soft targets in [0, 1] too."""
    return F.binary_cross_entropy_with_logits(logit.float(), target, reduction="none")
