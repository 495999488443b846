"""The acting policy's per-observation half as one frozen TorchScript graph, for a fixed agent.

`DreamerAgent.policy_readout` (encoder, posterior, actor) at batch 1 is a few dozen small ops;
run eagerly, Python and the dispatcher cost more than the arithmetic (0.37 ms against 0.15 ms
traced and frozen on the 2-core development machine). Tracing runs those same modules once and
records their ops; freezing folds the weights in as constants (and with them every cast and
transpose of a weight), so the graph computes exactly what the eager readout does (checked in
tests/dreamer/test_policy_equivalence.py) without the overhead. The weights are baked in: only
for an agent that no longer learns (a loaded checkpoint), never for the one being trained.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable

import gymnasium as gym
import torch


class _Readout(torch.nn.Module):
    """policy_readout as a module: inputs positional (deter, the latent's uniform numbers, the
    action's noise, then the encoder's keys in order). The random numbers come in as inputs
    (DreamerPolicy draws them from its own seeded generator): a draw inside the graph would
    come from torch's global RNG."""

    def __init__(self, agent, keys: list[str], explore: bool, sample_latent: bool) -> None:
        super().__init__()
        self.wm, self.ac = agent.wm, agent.ac  # registered, so tracing sees them as weights
        object.__setattr__(self, "agent", agent)
        self.keys, self.explore, self.sample_latent = keys, explore, sample_latent

    def forward(
        self, deter: torch.Tensor, uniform: torch.Tensor, noise: torch.Tensor, *obs: torch.Tensor
    ):
        # The undecorated method: inference mode cannot be traced; the caller provides it.
        readout = type(self.agent).policy_readout.__wrapped__
        action, state = readout(
            self.agent,
            dict(zip(self.keys, obs, strict=True)),
            deter,
            self.explore,
            uniform=uniform,
            noise=noise,
            sample_latent=self.sample_latent,
        )
        return action, state.stoch


def frozen_readout(
    agent, observation_space: gym.spaces.Dict, explore: bool, sample_latent: bool = True
) -> Callable[..., tuple[torch.Tensor, torch.Tensor]]:
    """f(deter (1, D), uniform (1, stoch), noise (1, act_dim), *obs (1, n) in
    `agent.wm.encoder.keys` order) -> (action, stoch); `uniform` is read only with
    sample_latent, `noise` only with explore."""
    keys = list(agent.wm.encoder.keys)
    module = _Readout(agent, keys, explore, sample_latent).eval()
    deter = agent.initial_state(1).deter
    uniform = torch.full((1, agent.wm.rssm.stoch), 0.5, device=deter.device)
    noise = torch.zeros((1, agent.act_dim), device=deter.device)
    example = [torch.zeros((1, *observation_space[k].shape), device=deter.device) for k in keys]
    with torch.no_grad(), warnings.catch_warnings():
        # The tracer warns that shapes and Python branches are fixed: batch 1 and these
        # observation shapes are all a policy ever sees. torch 2.15 marks TorchScript
        # deprecated in favour of torch.compile, which needs a C++ toolchain and tens of
        # seconds at start; agent.policy.frozen=false is the eager path.
        warnings.simplefilter("ignore", torch.jit.TracerWarning)
        warnings.simplefilter("ignore", FutureWarning)
        traced = torch.jit.trace(module, (deter, uniform, noise, *example), check_trace=False)
        return torch.jit.optimize_for_inference(torch.jit.freeze(traced))
