"""Drivers of a race: each an `agent=` option of its own, named by a small config node.

A driver node (`race.drivers` of f1exp-race, `race.opponents` of the single-car env):

    {agent: pure_pursuit, speed_scale: 0.85, name: pp85, policy: {lookahead_min: 1.0},
     checkpoint: null}

`agent` is the conf/agent/ option (composed as `agent=NAME` would compose it, so its
interpolations, `${track}` of pure pursuit for one, resolve against the race's config);
`policy` merges into that option's agent.policy; `checkpoint` is a learned agent's weights;
`speed_scale` multiplies every speed command the driver gives (its steering untouched); `name`
labels it in tables (default: the agent, with `xSCALE` when scaled).
"""

from __future__ import annotations

from collections.abc import Sequence

from omegaconf import DictConfig, OmegaConf

from f1exp.agents.build import build_policy, policy_context
from f1exp.agents.policy import Policy

DRIVER_KEYS = ("agent", "speed_scale", "name", "policy", "checkpoint")


class SpeedScaled(Policy):
    """A driver whose speed command is `scale` times its own (clipped to the action's range)."""

    def __init__(self, driver: Policy, scale: float, actions) -> None:
        self.driver, self.scale, self.actions = driver, float(scale), actions
        self.uses_pose = driver.uses_pose

    def act(self, obs):
        steer, speed = self.actions.to_command(self.driver.act(obs))
        return self.actions.to_action(steer, self.scale * speed)

    def reset(self) -> None:
        self.driver.reset()

    def seed(self, seed: int) -> None:
        self.driver.seed(seed)

    def prepare(self) -> None:
        self.driver.prepare()


def driver_node(node, key: str) -> DictConfig:
    """The node checked: a mapping with `agent` and only DRIVER_KEYS; `key` names it in errors."""
    if isinstance(node, str):  # `race.drivers=[ftg,pure_pursuit]`: just the agents
        node = {"agent": node}
    node = OmegaConf.create(node) if not isinstance(node, DictConfig) else node
    if not isinstance(node, DictConfig) or node.get("agent") is None:
        raise ValueError(f"{key}: each driver needs `agent` (a conf/agent/ option), got {node}")
    unknown = sorted(set(node.keys()) - set(DRIVER_KEYS))
    if unknown:
        raise ValueError(f"{key}: unknown driver key(s) {unknown}; a driver has {DRIVER_KEYS}")
    scale = node.get("speed_scale", 1.0)
    if not isinstance(scale, int | float) or not scale > 0:
        raise ValueError(f"{key}.speed_scale must be a number > 0, got {scale!r}")
    return node


def driver_label(node: DictConfig) -> str:
    if node.get("name") is not None:
        return str(node.name)
    scale = float(node.get("speed_scale", 1.0))
    return str(node.agent) if scale == 1.0 else f"{node.agent} x{scale:g}"


def driver_labels(nodes: Sequence, key: str) -> list[str]:
    """One label per driver, unique (a repeated one gets #2, #3, ...)."""
    labels = [driver_label(driver_node(n, f"{key}[{k}]")) for k, n in enumerate(nodes)]
    seen: dict[str, int] = {}
    out = []
    for label in labels:
        seen[label] = seen.get(label, 0) + 1
        out.append(label if labels.count(label) == 1 else f"{label}#{seen[label]}")
    return out


def driver_config(cfg: DictConfig, node: DictConfig) -> DictConfig:
    """`cfg` with its agent (and checkpoint) replaced by the driver's."""
    from f1exp.config import compose

    agent = compose([f"agent={node.agent}"]).agent
    if node.get("policy") is not None:
        agent.policy = OmegaConf.merge(agent.policy, node.policy)
    out = cfg.copy()
    out.agent = agent
    if node.get("checkpoint") is not None:
        out.checkpoint = str(node.checkpoint)
    return out


def build_driver(cfg: DictConfig, node, key: str, observation_space=None) -> Policy:
    """The driver of `node` (see the module) in cfg's env."""
    node = driver_node(node, key)
    one = driver_config(cfg, node)
    context = policy_context(one, observation_space)
    try:
        policy = build_policy(one, context=context)
    except (ValueError, TypeError, FileNotFoundError) as err:  # which driver, for the user
        raise ValueError(f"{key} (agent={node.agent}): {err}") from err
    scale = float(node.get("speed_scale", 1.0))
    return policy if scale == 1.0 else SpeedScaled(policy, scale, context.actions)


def build_drivers(cfg: DictConfig, nodes: Sequence, key: str, observation_space=None) -> list:
    """Every driver of a list of nodes (`key`: the list's config key, for errors)."""
    return [build_driver(cfg, n, f"{key}[{k}]", observation_space) for k, n in enumerate(nodes)]
