"""Build the configured driver as a Policy: `agent.policy` is a `_partial_` config node whose
factory is called with a PolicyContext (`agent=ftg`: FollowTheGap; `agent=dreamer`: the
checkpoint's agent, DreamerPolicy.from_checkpoint)."""

from __future__ import annotations

import numpy as np
from hydra.utils import instantiate
from omegaconf import DictConfig

from f1exp.agents.policy import Policy, PolicyContext
from f1exp.envs.factory import build_actions, build_lidar


def policy_context(
    cfg: DictConfig, observation_space, device: str = "cpu", rng: np.random.Generator | None = None
) -> PolicyContext:
    return PolicyContext(
        observation_space=observation_space,
        lidar=build_lidar(cfg.env),
        downsample=int(cfg.env.lidar.downsample),
        actions=build_actions(cfg.env),
        env=cfg.env,
        device=str(device),
        rng=rng,
    )


def make_policy(node: DictConfig, context: PolicyContext) -> Policy:
    """The policy a `_partial_` config node names, completed with `context`."""
    policy = instantiate(node, _convert_="all")(context=context)
    if not isinstance(policy, Policy):
        raise TypeError(f"{node.get('_target_')} built {type(policy).__name__}, not a Policy")
    return policy


def device_of(cfg: DictConfig) -> str:
    """cfg.device, with `auto` = CUDA when present (learned agents only), else CPU."""
    device = str(cfg.device)
    if device != "auto":
        return device
    if cfg.agent.get("learner") is None:  # a hand-written driver runs no torch
        return "cpu"
    import torch

    return "cuda" if torch.cuda.is_available() else "cpu"


def build_policy(cfg: DictConfig, observation_space, device: str = "cpu") -> Policy:
    """The policy of `agent=...` (cfg.agent.policy) for an env's observation space."""
    if cfg.agent.get("policy") is None:
        raise ValueError(f"agent={cfg.agent.get('name')} has no agent.policy node to drive with")
    return make_policy(cfg.agent.policy, policy_context(cfg, observation_space, device))
