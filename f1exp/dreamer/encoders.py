"""Observation encoders: a registry so the `encoder` config group picks one by `name`.

An encoder maps the observation dict, each key shaped (N, *shape), to tokens (N, out_dim) that
the RSSM posterior reads. New encoders (e.g. a CNN over a polar or bird's-eye image rasterised
from the "lidar" key) subclass `Encoder`, decorate themselves with `@register_encoder("name")`,
and are chosen with `encoder=name`; every key of the encoder's config node except `name` and
`decoder` is passed to the constructor as a keyword argument. The LiDAR image encoders live in
lidar_encoders.py (registered when f1exp.dreamer is imported).
"""

from __future__ import annotations

from collections.abc import Mapping

import gymnasium as gym
import torch
from torch import nn

from .nets import MLP
from .transforms import symlog

ENCODERS: dict[str, type[Encoder]] = {}


def register_encoder(name: str):
    def deco(cls: type[Encoder]) -> type[Encoder]:
        if name in ENCODERS:
            raise ValueError(f"encoder {name!r} registered twice")
        ENCODERS[name] = cls
        cls.registry_name = name
        return cls

    return deco


def vector_keys(obs_space: gym.spaces.Dict, keys: list[str] | None) -> list[str]:
    """The 1-D Box keys to use: `keys` if given (validated), else all of them, sorted."""
    if not isinstance(obs_space, gym.spaces.Dict):
        raise TypeError(f"observation space must be a gymnasium.spaces.Dict, got {obs_space}")
    chosen = sorted(obs_space.spaces) if keys is None else list(keys)
    for key in chosen:
        if key not in obs_space.spaces:
            raise KeyError(
                f"encoder.keys: {key!r} is not an observation key ({sorted(obs_space.spaces)})"
            )
        space = obs_space[key]
        if not isinstance(space, gym.spaces.Box) or len(space.shape) != 1:
            raise ValueError(
                f"observation {key!r} must be a 1-D Box for a vector encoder, got {space}"
            )
    return chosen


class Encoder(nn.Module):
    """Base class: obs dict -> tokens (N, out_dim). Subclasses set `keys` and `out_dim`."""

    registry_name = "base"
    keys: list[str]
    out_dim: int

    def __init__(self, obs_space: gym.spaces.Dict, units: int, norm: str, act: str, eps: float):
        super().__init__()
        self.obs_space = obs_space

    def forward(self, obs: Mapping[str, torch.Tensor]) -> torch.Tensor:
        raise NotImplementedError(f"{type(self).__name__} must implement forward")


@register_encoder("mlp")
class MLPEncoder(Encoder):
    """Reference 'simple' encoder for vector inputs: symlog of the concatenated keys, then
    `layers` x (Linear, Norm, SiLU) of `units` (rssm.py `Encoder`, vector branch)."""

    def __init__(
        self,
        obs_space: gym.spaces.Dict,
        units: int,
        norm: str,
        act: str,
        eps: float,
        layers: int,
        symlog: bool,
        keys: list[str] | None,
    ):
        super().__init__(obs_space, units, norm, act, eps)
        if layers < 1:
            raise ValueError(f"encoder.layers must be >= 1, got {layers}")
        self.keys = vector_keys(obs_space, keys)
        self.symlog = symlog
        inp = sum(obs_space[k].shape[0] for k in self.keys)
        self.mlp = MLP(inp, units, layers, norm, act, eps)
        self.out_dim = units

    def forward(self, obs: Mapping[str, torch.Tensor]) -> torch.Tensor:
        x = torch.cat([obs[k] for k in self.keys], -1)
        return self.mlp(symlog(x) if self.symlog else x)


def build_encoder(
    cfg: Mapping, obs_space: gym.spaces.Dict, units: int, norm: str, act: str, eps: float
) -> Encoder:
    # `decoder` (the reconstruction target) is read by the world model: decoders.build_decoder.
    params = {k: v for k, v in dict(cfg).items() if k not in ("name", "decoder")}
    name = cfg.get("name")
    if name not in ENCODERS:
        raise KeyError(f"encoder.name {name!r} is not registered; known: {sorted(ENCODERS)}")
    try:
        return ENCODERS[name](obs_space, units, norm, act, eps, **params)
    except TypeError as err:
        raise TypeError(f"encoder={name}: bad config keys {sorted(params)}: {err}") from err
