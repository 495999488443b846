"""A checkpoint is driven under its own observation contract (f1exp-eval, f1exp-leaderboard,
f1exp-drive).

A checkpoint's weights read the observations and act on the actions of the contract it was
trained under (f1exp.sensors.observation: env.lidar beams, fov, ranges, offset and pooling,
env.speed_scale, env.action.steer_max / v_min / v_max). So when `checkpoint=` is given to a
learned agent, those keys of the composed config take the checkpoint's values, and each one that
changes is logged on its own line:

    env.action.v_max: 5.0 -> 8.0 (from the checkpoint)

`f1exp-eval agent=dreamer checkpoint=experiments/results/generalist/agent.pt track=oval` thus
drives the 8 m/s generalist with the default env settings. Only the contract's keys are adopted:
the track, the simulator, the LiDAR noise, the domain randomisation and the episode rules stay
as composed. A contract key that the command line sets itself (`env.action.v_max=6.0`, or a node
or group above it: `env.action={...}`, `env=...`) to another value than the checkpoint's is
refused, with the overrides that would fit: the user asked for something the weights cannot do.
"""

from __future__ import annotations

import copy
import logging
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from f1exp.sensors.observation import ObservationContract
from f1exp.sensors.saved_contract import saved_contract

log = logging.getLogger(__name__)


def adopt_checkpoint_contract(cfg: DictConfig, overrides: list[str] | None = None) -> DictConfig:
    """`cfg` with the observation contract of its checkpoint (a copy; `cfg` itself when there
    is no checkpoint to drive or nothing differs). `overrides`: the command line's (default:
    Hydra's task overrides, none outside a Hydra app)."""
    if cfg.agent.get("learner") is None or cfg.get("checkpoint") is None:
        return cfg  # a hand-written driver: no checkpoint, nothing to adopt
    path = Path(cfg.checkpoint)
    if overrides is None:
        overrides = command_line_overrides()
    return adopt_contract(cfg, saved_contract(path), overrides, path)


def adopt_contract(
    cfg: DictConfig, saved: ObservationContract, overrides: list[str], source
) -> DictConfig:
    """`cfg` with `saved`'s values at every contract key where they differ; refused (ValueError)
    where one of `overrides` set the key itself. `source` names the checkpoint in messages."""
    diffs = ObservationContract.from_env(cfg.env).differences(saved)
    if not diffs:
        return cfg
    explicit = [key for key in map(override_key, overrides) if key]
    conflicts = [d for d in diffs if any(_covers(key, f"env.{d[0]}") for key in explicit)]
    if conflicts:
        given = " ".join(f"env.{k}={mine}" for k, mine, _ in conflicts)
        fits = " ".join(f"env.{k}={theirs}" for k, _, theirs in conflicts)
        raise ValueError(
            f"{given}: checkpoint {source} was trained under another observation contract; "
            f"the overrides that fit it: {fits} (or leave these keys out: the checkpoint's "
            "values are then adopted)"
        )
    out = copy.deepcopy(cfg)
    for key, mine, theirs in diffs:
        OmegaConf.update(out, f"env.{key}", theirs, merge=False)
        log.info("env.%s: %s -> %s (from the checkpoint)", key, mine, theirs)
    return out


def override_key(override: str) -> str:
    """The config key a command-line override sets: `env.action.v_max=6` -> env.action.v_max,
    `env=fast` (a group) -> env, `~env.lidar` -> env.lidar."""
    key = override.partition("=")[0].lstrip("+~").split("@")[0]
    return key.replace("/", ".")


def _covers(override: str, key: str) -> bool:
    return key == override or key.startswith(override + ".")


def command_line_overrides() -> list[str]:
    from hydra.core.hydra_config import HydraConfig

    return list(HydraConfig.get().overrides.task) if HydraConfig.initialized() else []
