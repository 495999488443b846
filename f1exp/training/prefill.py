"""Prefill policies: what drives the training envs before the agent does (`prefill=` group).

Each is a `_partial_` config node completed with a PolicyContext (f1exp.agents.build), one per
env; they draw their randomness from the context's generator, shared by all of them.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from f1exp.agents.policy import Policy, PolicyContext


class RandomPolicy(Policy):
    """Uniform random actions, smoothed so the car drives rather than vibrates."""

    def __init__(self, context: PolicyContext, smoothing: float) -> None:
        self.rng = context.rng
        self.smoothing = smoothing
        self.reset()

    def reset(self) -> None:
        self.action = np.zeros(2, dtype=np.float32)

    def act(self, obs):
        target = self.rng.uniform(-1.0, 1.0, 2)
        self.action = (self.smoothing * self.action + (1 - self.smoothing) * target).astype(
            np.float32
        )
        return self.action


class NoisyPolicy(Policy):
    """A base driver with Gaussian action noise: diverse prefill data, some of it off-line.

    `base` is an agent node (conf/agent/) whose `policy` Hydra has already made a factory."""

    def __init__(self, context: PolicyContext, base: Mapping, noise: float) -> None:
        self.base = base["policy"](context=context)
        self.rng, self.std = context.rng, noise

    def reset(self) -> None:
        self.base.reset()

    def act(self, obs):
        a = self.base.act(obs) + self.rng.normal(0.0, self.std, 2)
        return np.clip(a, -1.0, 1.0).astype(np.float32)
