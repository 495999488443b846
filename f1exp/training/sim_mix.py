"""Training and evaluating on several simulators at once (`trainer.sims`).

`trainer.sims: [single_track, mujoco]` gives training env i the simulator `sims[i % len(sims)]`
(so 4 envs are 2 and 2) and has the periodic evaluation drive every track on every simulator of
the list, best.pt chosen on all of them together: one policy for both car models, rather than
one fine-tuned on each that forgets the other. A name listed twice gets twice the training envs
(`[mujoco, single_track, mujoco, mujoco]`: 3 of 4 on MuJoCo) and is evaluated once. null (the
default): every env runs `sim`.

A listed simulator whose config has the same `_target_` as `sim` is `sim` itself, with every
override the command line gave it; the others are their conf/sim/ option as composed (their
`sim_tuning.*` keys from the preset still apply: they are interpolations of the root).
"""

from __future__ import annotations

from omegaconf import DictConfig, ListConfig

from f1exp.config import compose


def sim_names(cfg: DictConfig) -> list[str]:
    """trainer.sims as a list of conf/sim/ option names; [] when not set."""
    sims = cfg.get("trainer", {}).get("sims")
    if sims is None:
        return []
    if not isinstance(sims, ListConfig | list) or not sims:
        raise ValueError(
            f"trainer.sims must be null or a non-empty list of sim options, got {sims!r}"
        )
    return [str(name) for name in sims]


def with_sim(cfg: DictConfig, name: str) -> DictConfig:
    """A copy of `cfg` whose `sim` is the conf/sim/ option `name`."""
    try:
        node = compose([f"sim={name}"]).sim
    except Exception as err:  # Hydra's MissingConfigException lists the options
        raise ValueError(f"trainer.sims: {name!r} is not a sim option: {err}") from err
    out = cfg.copy()
    if node.get("_target_") != cfg.sim.get("_target_"):
        out.sim = node
    return out


def env_configs(cfg: DictConfig, num_envs: int) -> list[DictConfig]:
    """The config of each training env: `cfg` itself, or with trainer.sims its i-th simulator."""
    names = sim_names(cfg)
    if not names:
        return [cfg] * num_envs
    return [with_sim(cfg, names[i % len(names)]) for i in range(num_envs)]
