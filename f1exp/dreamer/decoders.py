"""Vector decoder: the model state predicts symlog(observation) of each key, trained by
squared error summed over that key's dimensions (reference `symlog_mse` output).
`build_decoder` builds the one the encoder config's `decoder` node names (conf/encoder/decoder/:
this one, or the LiDAR image decoder of lidar_decoders.py)."""

from __future__ import annotations

from collections.abc import Mapping

import gymnasium as gym
import torch
from hydra.utils import instantiate
from torch import nn

from .encoders import vector_keys
from .nets import MLP, Linear
from .transforms import symlog


class MLPDecoder(nn.Module):
    """feat (N, F) -> one MLP shared by all keys, then one linear output per key (fused)."""

    def __init__(
        self,
        feat_dim: int,
        obs_space: gym.spaces.Dict,
        encoder: nn.Module,
        units: int,
        layers: int,
        norm: str,
        act: str,
        eps: float,
        outscale: float,
        keys: list[str] | None = None,
    ):
        """Reconstructs `keys`, by default every key the encoder reads."""
        super().__init__()
        self.keys = vector_keys(obs_space, list(encoder.keys) if keys is None else keys)
        self.sizes = [obs_space[k].shape[0] for k in self.keys]
        self.mlp = MLP(feat_dim, units, layers, norm, act, eps)
        self.out = Linear(self.mlp.out_dim, sum(self.sizes), outscale=outscale)

    def forward(self, feat: torch.Tensor) -> dict[str, torch.Tensor]:
        """Predictions in symlog space, per key."""
        out = self.out(self.mlp(feat))
        return dict(zip(self.keys, out.split(self.sizes, -1), strict=True))

    def loss(
        self, preds: Mapping[str, torch.Tensor], obs: Mapping[str, torch.Tensor]
    ) -> dict[str, torch.Tensor]:
        """Per key: sum over dims of (pred - symlog(target))^2, shape of the batch dims."""
        return {k: (preds[k] - symlog(obs[k])).square().sum(-1) for k in self.keys}


def build_decoder(
    node: Mapping,
    encoder: nn.Module,
    feat_dim: int,
    obs_space: gym.spaces.Dict,
    units: int,
    layers: int,
    norm: str,
    act: str,
    eps: float,
    outscale: float,
) -> nn.Module:
    """The decoder the encoder config's `decoder` node names, a `_partial_` completed here."""
    if node is None or "_target_" not in node:
        raise KeyError("encoder.decoder has no _target_ (conf/encoder/decoder/*.yaml)")
    factory = instantiate(node, _convert_="all")
    common = dict(units=units, layers=layers, norm=norm, act=act, eps=eps, outscale=outscale)
    return factory(feat_dim=feat_dim, obs_space=obs_space, encoder=encoder, **common)
