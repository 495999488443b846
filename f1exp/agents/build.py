"""Build the configured driver as a Policy: `agent.policy` is a `_partial_` config node whose
factory is called with a PolicyContext (`agent=ftg`: FollowTheGap; `agent=dreamer`: the
checkpoint's agent, DreamerPolicy.from_checkpoint)."""

from __future__ import annotations

import numpy as np
from hydra.utils import instantiate
from omegaconf import DictConfig

from f1exp.agents.policy import Policy, PolicyContext
from f1exp.envs.factory import contract_actions
from f1exp.sensors.observation import ObservationContract


def policy_context(
    cfg: DictConfig,
    observation_space=None,
    device: str = "cpu",
    rng: np.random.Generator | None = None,
    contract: ObservationContract | None = None,
) -> PolicyContext:
    """The context of cfg's env: its observation contract (built from cfg.env unless the caller
    has it already), its action scaling and its observation space (the contract's unless the
    caller gives the env's)."""
    contract = ObservationContract.from_env(cfg.env) if contract is None else contract
    if observation_space is None:
        observation_space = contract.observation_space()
    return PolicyContext(
        observation_space=observation_space,
        contract=contract,
        actions=contract_actions(contract),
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


def build_policy(
    cfg: DictConfig,
    observation_space=None,
    device: str = "cpu",
    context: PolicyContext | None = None,
) -> Policy:
    """The policy of `agent=...` (cfg.agent.policy) for an env's observation space, or for the
    caller's `context` (which then holds the observation space and the device)."""
    if cfg.agent.get("policy") is None:
        raise ValueError(f"agent={cfg.agent.get('name')} has no agent.policy node to drive with")
    if context is None:
        context = policy_context(cfg, observation_space, device)
    return make_policy(cfg.agent.policy, context)
