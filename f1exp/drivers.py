"""Build the configured driver (`agent=ftg|dreamer`) as a Policy for an env's spaces."""

from __future__ import annotations

from omegaconf import DictConfig

from f1exp.agents.policy import Policy
from f1exp.envs.factory import build_actions, build_lidar


def build_policy(cfg: DictConfig, observation_space, device: str = "cpu") -> Policy:
    name = cfg.agent.name
    if name == "ftg":
        from f1exp.agents.ftg import FollowTheGap

        params = {k: v for k, v in cfg.agent.items() if k != "name"}
        return FollowTheGap(
            lidar=build_lidar(cfg.env),
            downsample=int(cfg.env.lidar.downsample),
            actions=build_actions(cfg.env),
            **params,
        )
    if name == "dreamer":
        if cfg.checkpoint is None:
            raise ValueError("agent=dreamer needs checkpoint=PATH (a file written by f1exp-train)")
        from f1exp.dreamer.policy import DreamerPolicy

        return DreamerPolicy.from_checkpoint(
            cfg.checkpoint, observation_space, device=device, cfg=cfg
        )
    raise ValueError(f"agent.name must be 'ftg' or 'dreamer', got {name!r}")
