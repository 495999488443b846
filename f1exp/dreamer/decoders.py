"""Vector decoder: the model state predicts symlog(observation) of each key, trained by
squared error summed over that key's dimensions (reference `symlog_mse` output).
`build_decoder` picks it or the LiDAR image decoder from the encoder config's `decoder` node."""

from __future__ import annotations

from collections.abc import Mapping

import gymnasium as gym
import torch
from torch import nn

from .encoders import vector_keys
from .nets import MLP, Linear
from .transforms import symexp, symlog


class MLPDecoder(nn.Module):
    """feat (N, F) -> one MLP shared by all keys, then one linear output per key (fused)."""

    def __init__(
        self,
        feat_dim: int,
        obs_space: gym.spaces.Dict,
        units: int,
        layers: int,
        norm: str,
        act: str,
        eps: float,
        outscale: float,
        keys: list[str] | None = None,
    ):
        super().__init__()
        self.keys = vector_keys(obs_space, keys)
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

    @staticmethod
    def observation(preds: Mapping[str, torch.Tensor]) -> dict[str, torch.Tensor]:
        """Predicted observations in their own units (for reports / open-loop videos)."""
        return {k: symexp(v) for k, v in preds.items()}


DECODER_TARGETS = ("scan", "image")


def build_decoder(
    spec: Mapping | None,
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
    """The reconstruction the encoder config's `decoder` node asks for:
    - absent (encoder=mlp and configs written before the node existed) or `target: scan`: the
      MLP decoder of every 1-D key, the scan included (symlog MSE);
    - `target: image` (LiDAR image encoders): the encoder's raster of the scan through a
      transposed-conv decoder, `image_loss: bce | mse` (lidar_decoders.py)."""
    target = "scan" if spec is None else spec.get("target")
    if target not in DECODER_TARGETS:
        raise ValueError(f"encoder.decoder.target = {target!r}: use one of {DECODER_TARGETS}")
    common = dict(norm=norm, act=act, eps=eps, outscale=outscale)
    if target == "scan":
        return MLPDecoder(feat_dim, obs_space, units, layers, **common)
    # Imported here: lidar_decoders builds on MLPDecoder above.
    from .lidar_decoders import LidarImageDecoder
    from .lidar_encoders import LidarImageEncoder

    if not isinstance(encoder, LidarImageEncoder):
        raise ValueError(
            f"encoder.decoder.target = image needs a LiDAR image encoder (cnn_polar, cnn_bev, "
            f"conv1d), got {type(encoder).__name__}"
        )
    if "image_loss" not in spec:
        raise KeyError("encoder.decoder.image_loss is missing (bce | mse)")
    return LidarImageDecoder(
        feat_dim, obs_space, encoder, spec["image_loss"], units, layers, **common
    )
