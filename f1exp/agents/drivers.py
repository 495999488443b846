"""Drivers of a race: each an `agent=` option of its own, named by a small config node.

A driver node (`race.drivers` of f1exp-race, `race.opponents` of the single-car env):

    {agent: pure_pursuit, speed_scale: 0.85, name: pp85, policy: {lookahead_min: 1.0},
     checkpoint: null}

`agent` is the conf/agent/ option (composed as `agent=NAME` would compose it, so its
interpolations, `${track}` of pure pursuit for one, resolve against the race's config);
`policy` merges into that option's agent.policy; `checkpoint` is a learned agent's weights;
`speed_scale` multiplies every speed command the driver gives (its steering untouched); `name`
labels it in tables (default: the agent, with `xSCALE` when scaled).

A learned driver with a checkpoint (`{agent: dreamer, checkpoint: .../agent.pt}`) drives under
the checkpoint's observation contract, in its own car (`driver_envs`: the race builds that car
from it; the other cars keep theirs), each key that changes logged as f1exp-eval logs it
(f1exp.evaluation.adoption). All cars of a race share one LiDAR geometry (the fleet casts one
sensor), so a checkpoint trained with other beams, field of view, ranges or offset is refused
with the env.lidar overrides that would fit it.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from f1exp.agents.build import build_policy, policy_context
from f1exp.agents.policy import Policy
from f1exp.checkpoint import CheckpointError
from f1exp.envs.multi_car import SHARED_LIDAR
from f1exp.sensors.observation import ObservationContract
from f1exp.sensors.saved_contract import saved_contract

log = logging.getLogger(__name__)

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

    def use_track(self, track) -> None:
        self.driver.use_track(track)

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


def checkpoint_env(cfg: DictConfig, node, key: str) -> DictConfig | None:
    """The env node a learned driver with a checkpoint drives under (cfg.env with the
    checkpoint's observation contract, see the module); None for a driver that drives under
    cfg.env as it is (a hand-written one, or one trained under cfg.env's contract)."""
    node = driver_node(node, key)
    one = driver_config(cfg, node)
    if one.agent.get("learner") is None or one.get("checkpoint") is None:
        return None
    path = Path(one.checkpoint)
    try:
        saved = saved_contract(path)
    except (CheckpointError, OSError) as err:
        raise ValueError(f"{key} (agent={node.agent}): {err}") from err
    diffs = ObservationContract.from_env(cfg.env).differences(saved)
    if not diffs:
        return None
    sensor = [d for d in diffs if d[0] in {f"lidar.{k}" for k in SHARED_LIDAR}]
    if sensor:
        trained = " ".join(f"env.{k}={theirs}" for k, _, theirs in sensor)
        race = " ".join(f"env.{k}={mine}" for k, mine, _ in sensor)
        raise ValueError(
            f"{key} (agent={node.agent}): checkpoint {path} was trained with {trained}, the "
            f"race's LiDAR has {race}: the cars of a race share one LiDAR geometry (the fleet "
            f"casts one sensor); race with {trained}, or without this driver"
        )
    env = OmegaConf.create(OmegaConf.to_container(cfg.env, resolve=True))
    for k, mine, theirs in diffs:
        OmegaConf.update(env, k, theirs, merge=False)
        log.info("%s: env.%s: %s -> %s (from its checkpoint)", key, k, mine, theirs)
    return env


def driver_envs(cfg: DictConfig, nodes: Sequence, key: str) -> list[DictConfig]:
    """The env node each driver's car is built from (`build_parallel_env(car_envs=...)`)."""
    envs = [checkpoint_env(cfg, n, f"{key}[{k}]") for k, n in enumerate(nodes)]
    return [cfg.env if env is None else env for env in envs]


def build_driver(cfg: DictConfig, node, key: str, observation_space=None) -> Policy:
    """The driver of `node` (see the module) in cfg's env (`observation_space`: its cars',
    unless the driver drives under its checkpoint's contract, whose space it then takes)."""
    node = driver_node(node, key)
    one = driver_config(cfg, node)
    env = checkpoint_env(cfg, node, key)
    if env is not None:
        one.env, observation_space = env, None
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
