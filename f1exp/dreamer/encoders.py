"""Observation encoders: the `encoder` config group names one by `_target_`.

An encoder maps the observation dict, each key shaped (N, *shape), to tokens (N, out_dim) that
the RSSM posterior reads. A new encoder subclasses `Encoder` and gets a YAML file in
conf/encoder/ with `_target_: your.module.YourEncoder` and `_partial_: true`: the world model
calls that partial with obs_space, units, norm, act and eps (`build_encoder`); every other key of
the node but `decoder` (what the world model reconstructs, its own `_target_`) is a constructor
argument. The LiDAR image encoders live in lidar_encoders.py.
"""

from __future__ import annotations

from collections.abc import Mapping

import gymnasium as gym
import torch
from hydra.utils import instantiate
from torch import nn

from .nets import MLP
from .transforms import symlog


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

    keys: list[str]
    out_dim: int

    def __init__(self, obs_space: gym.spaces.Dict, units: int, norm: str, act: str, eps: float):
        super().__init__()
        self.obs_space = obs_space

    def forward(self, obs: Mapping[str, torch.Tensor]) -> torch.Tensor:
        raise NotImplementedError(f"{type(self).__name__} must implement forward")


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
    node: Mapping, obs_space: gym.spaces.Dict, units: int, norm: str, act: str, eps: float
) -> Encoder:
    """The encoder an `encoder` config node names (its `decoder` node is the world model's)."""
    settings = {k: v for k, v in node.items() if k != "decoder"}
    if "_target_" not in settings:
        raise KeyError("the encoder config node has no _target_ (conf/encoder/*.yaml)")
    factory = instantiate(settings, _convert_="all")
    try:
        encoder = factory(obs_space=obs_space, units=units, norm=norm, act=act, eps=eps)
    except TypeError as err:  # a key the constructor does not take, or one it lacks
        raise TypeError(f"encoder {settings['_target_']}: {err}") from err
    if not isinstance(encoder, Encoder):
        raise TypeError(
            f"encoder {settings['_target_']} built {type(encoder).__name__}, not an Encoder"
        )
    return encoder
