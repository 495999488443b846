"""Typed views of the `agent` (conf/agent/dreamer.yaml) and `model` (conf/model/*.yaml) config
nodes. The schemas carry no defaults: every value comes from the YAML, and a missing, unknown or
mistyped key fails here with its full name."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from omegaconf import MISSING, DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException


@dataclass
class ReplayCfg:
    capacity: int = MISSING
    batch: int = MISSING
    length: int = MISSING
    lidar_key: str = MISSING


@dataclass
class RSSMCfg:
    unimix: float = MISSING
    free_nats: float = MISSING
    imglayers: int = MISSING
    obslayers: int = MISSING
    dynlayers: int = MISSING


@dataclass
class HeadCfg:
    layers: int = MISSING
    outscale: float = MISSING


@dataclass
class ActorCfg:
    layers: int = MISSING
    outscale: float = MISSING
    minstd: float = MISSING
    maxstd: float = MISSING


@dataclass
class TwoHotCfg:
    bins: int = MISSING
    limit: float = MISSING


@dataclass
class LossScales:
    rec: float = MISSING
    rew: float = MISSING
    con: float = MISSING
    dyn: float = MISSING
    rep: float = MISSING
    policy: float = MISSING
    value: float = MISSING
    repval: float = MISSING


@dataclass
class SlowCfg:
    rate: float = MISSING
    every: int = MISSING


@dataclass
class RetNormCfg:
    rate: float = MISSING
    limit: float = MISSING
    perclo: float = MISSING
    perchi: float = MISSING


@dataclass
class OptCfg:
    lr: float = MISSING
    eps: float = MISSING
    beta1: float = MISSING
    beta2: float = MISSING
    warmup: int = MISSING
    clip: str = MISSING
    agc: float = MISSING
    agc_pmin: float = MISSING
    max_norm: float = MISSING


@dataclass
class CpuMemoryCfg:
    retain: bool = MISSING
    mmap_threshold: int = MISSING
    trim_threshold: int = MISSING
    top_pad: int = MISSING


@dataclass
class AgentCfg:
    name: str = MISSING
    replay: ReplayCfg = field(default_factory=ReplayCfg)
    norm: str = MISSING
    norm_eps: float = MISSING
    act: str = MISSING
    rssm: RSSMCfg = field(default_factory=RSSMCfg)
    decoder: HeadCfg = field(default_factory=HeadCfg)
    reward_head: HeadCfg = field(default_factory=HeadCfg)
    continue_head: HeadCfg = field(default_factory=HeadCfg)
    twohot: TwoHotCfg = field(default_factory=TwoHotCfg)
    actor: ActorCfg = field(default_factory=ActorCfg)
    critic: HeadCfg = field(default_factory=HeadCfg)
    loss_scales: LossScales = field(default_factory=LossScales)
    imag_length: int = MISSING
    imag_last: int = MISSING
    horizon: float = MISSING
    contdisc: bool = MISSING
    lam: float = MISSING
    actent: float = MISSING
    actor_grad: str = MISSING
    slowreg: float = MISSING
    slowtar: bool = MISSING
    slow_critic: SlowCfg = field(default_factory=SlowCfg)
    retnorm: RetNormCfg = field(default_factory=RetNormCfg)
    reward_grad: bool = MISSING
    repval_loss: bool = MISSING
    repval_grad: bool = MISSING
    opt: OptCfg = field(default_factory=OptCfg)
    compute_dtype: str = MISSING
    compile: bool = MISSING
    cpu_memory: CpuMemoryCfg = field(default_factory=CpuMemoryCfg)


@dataclass
class ModelCfg:
    deter: int = MISSING
    hidden: int = MISSING
    stoch: int = MISSING
    classes: int = MISSING
    units: int = MISSING
    enc_units: int = MISSING
    dec_units: int = MISSING
    blocks: int = MISSING
    # Channels of the first conv stage of the LiDAR image encoders, which read it as
    # ${model.cnn_depth} (conf/encoder/cnn_*.yaml). Every preset sets it; it may be absent
    # (None) only in configs saved before it existed, whose checkpoints must still load.
    cnn_depth: int | None = None


# Keys Hydra may add to a group node that are not hyperparameters.
HYDRA_KEYS = ("_target_", "_partial_", "_recursive_", "_convert_")


def _typed(schema: type, node: Any, where: str):
    if node is None:
        raise KeyError(f"config node {where!r} is missing (conf/{where}/*.yaml)")
    raw = OmegaConf.create(node) if not isinstance(node, DictConfig) else node
    raw = OmegaConf.masked_copy(raw, [k for k in raw if k not in HYDRA_KEYS])
    try:
        merged = OmegaConf.merge(OmegaConf.structured(schema), raw)
        obj = OmegaConf.to_object(merged)
    except OmegaConfBaseException as err:
        raise ValueError(f"bad config node {where!r} (conf/{where}/): {err}") from err
    return obj


def _get(cfg: Any, key: str):
    if isinstance(cfg, dict | DictConfig):
        return cfg.get(key)
    return getattr(cfg, key, None)


def parse(cfg: Any) -> tuple[AgentCfg, ModelCfg, dict]:
    """(agent, model, encoder) from a root config (DictConfig, dict or object with those
    attributes). The encoder node stays a plain dict: its keys belong to the chosen encoder."""
    agent = _typed(AgentCfg, _get(cfg, "agent"), "agent")
    model = _typed(ModelCfg, _get(cfg, "model"), "model")
    enc = _get(cfg, "encoder")
    if enc is None:
        raise KeyError("config node 'encoder' is missing (conf/encoder/*.yaml)")
    enc = OmegaConf.to_container(enc, resolve=True) if isinstance(enc, DictConfig) else dict(enc)
    if agent.opt.clip not in ("agc", "global_norm", "none"):
        raise ValueError(f"agent.opt.clip = {agent.opt.clip!r}: use agc | global_norm | none")
    return agent, model, {k: v for k, v in enc.items() if k not in HYDRA_KEYS}
