"""LaProp-style optimiser of the reference (embodied/jax/opt.py and agent.py `_make_opt`):

    g   <- clip(g)                                  AGC per parameter, global norm, or none
    nu  <- beta2 nu + (1 - beta2) g^2               RMS first ...
    u   <- g / (sqrt(nu / (1 - beta2^t)) + eps)
    mu  <- beta1 mu + (1 - beta1) u                 ... then momentum (LaProp, Ziyin et al. 2020)
    p   <- p - lr_t mu / (1 - beta1^t)

AGC (Brock et al. 2021, per parameter tensor as the reference): g <- g / max(1, |g| / (agc
max(pmin, |p|))). The warm-up is optax.linear_schedule(0, lr, warmup) as the reference uses it:
update number c (counting from 0) has lr c / warmup, so the very first update does not move.

The reference trains world model, actor and critic with one such optimiser over the sum of their
losses (their gradients do not overlap except through the replayed-value loss); `groups` only
names the parameter sets for metrics. All arithmetic uses torch._foreach ops: a few dispatches
per update instead of several per tensor.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import torch


class LaProp:
    def __init__(
        self,
        groups: Mapping[str, Sequence[torch.nn.Parameter]],
        lr: float,
        eps: float,
        beta1: float,
        beta2: float,
        warmup: int,
        clip: str,
        agc: float,
        agc_pmin: float,
        max_norm: float,
    ):
        if clip not in ("agc", "global_norm", "none"):
            raise ValueError(f"agent.opt.clip = {clip!r}: use agc | global_norm | none")
        self.names = list(groups)
        self.params = [p for name in self.names for p in groups[name]]
        # Group number of each parameter tensor, for per-group gradient norms.
        self.group_index = torch.tensor([i for i, n in enumerate(self.names) for _ in groups[n]])
        if len({id(p) for p in self.params}) != len(self.params):
            raise ValueError("a parameter appears in two optimiser groups")
        self.lr, self.eps, self.beta1, self.beta2, self.warmup = lr, eps, beta1, beta2, warmup
        self.clip, self.agc, self.agc_pmin, self.max_norm = clip, agc, agc_pmin, max_norm
        self.nu = [torch.zeros_like(p) for p in self.params]
        self.mu = [torch.zeros_like(p) for p in self.params]
        self.count = 0  # updates applied so far

    def zero_grad(self) -> None:
        for p in self.params:
            p.grad = None

    def current_lr(self) -> float:
        """Learning rate of the next update."""
        if self.warmup and self.count < self.warmup:
            return self.lr * self.count / self.warmup
        return self.lr

    def _grads(self) -> list[torch.Tensor]:
        return [torch.zeros_like(p) if p.grad is None else p.grad for p in self.params]

    @torch.no_grad()
    def step(self) -> tuple[bool, dict[str, torch.Tensor]]:
        """Apply one update from the parameters' .grad. Returns (applied, metrics); when any
        gradient is non-finite nothing changes (parameters and moments) and applied is False."""
        grads = self._grads()
        norms = torch.stack(torch._foreach_norm(grads))
        total = norms.square().sum().sqrt()
        metrics = {"grad_norm": total}
        index = self.group_index.to(norms.device)
        sq = torch.zeros(len(self.names), device=norms.device).index_add_(0, index, norms.square())
        for name, value in zip(self.names, sq.sqrt().unbind(), strict=True):
            metrics[f"grad_norm/{name}"] = value
        if not bool(torch.isfinite(total)):
            return False, metrics
        if self.clip == "agc":
            pnorms = torch.stack(torch._foreach_norm(self.params))
            upper = self.agc * pnorms.clamp_min(self.agc_pmin)
            factor = 1.0 / (norms / upper).clamp_min(1.0)
            metrics["clip_fraction"] = (factor < 1.0).float().mean()
            torch._foreach_mul_(grads, list(factor.unbind()))
        elif self.clip == "global_norm":
            factor = (self.max_norm / total).clamp_max(1.0)
            metrics["clip_fraction"] = (factor < 1.0).float()
            torch._foreach_mul_(grads, factor)
        lr = self.current_lr()
        self.count += 1
        torch._foreach_mul_(self.nu, self.beta2)
        torch._foreach_addcmul_(self.nu, grads, grads, value=1.0 - self.beta2)
        denom = torch._foreach_div(self.nu, 1.0 - self.beta2**self.count)
        torch._foreach_sqrt_(denom)
        torch._foreach_add_(denom, self.eps)
        update = torch._foreach_div(grads, denom)
        torch._foreach_lerp_(self.mu, update, 1.0 - self.beta1)
        torch._foreach_add_(self.params, self.mu, alpha=-lr / (1.0 - self.beta1**self.count))
        metrics["lr"] = torch.tensor(lr)
        return True, metrics

    def state_dict(self) -> dict:
        return {
            "count": self.count,
            "nu": [t.clone() for t in self.nu],
            "mu": [t.clone() for t in self.mu],
        }

    def load_state_dict(self, state: Mapping) -> None:
        if len(state["nu"]) != len(self.params) or len(state["mu"]) != len(self.params):
            raise ValueError(
                f"optimiser state has {len(state['nu'])} tensors, model has {len(self.params)}"
            )
        for dst, src in zip(self.nu + self.mu, list(state["nu"]) + list(state["mu"]), strict=True):
            if dst.shape != src.shape:
                raise ValueError(f"optimiser state shape {tuple(src.shape)} != {tuple(dst.shape)}")
            dst.copy_(src)
        self.count = int(state["count"])


def count_params(params: Sequence[torch.nn.Parameter]) -> int:
    return sum(math.prod(p.shape) for p in params)
