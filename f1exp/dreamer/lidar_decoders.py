"""Image reconstruction for the LiDAR image encoders (`encoder/decoder=image`).

The model state predicts the encoder's own raster of the scan through the mirror of its CNN
(cnn.ConvTransposeStack), while the other vector keys keep the MLP decoder (symlog MSE). The
image loss is summed over pixels, as the reference sums its image MSE: `bce` reads the output
as logits of the pixel values in [0, 1] (binary cross-entropy with soft targets: the 0.5 of an
unknown pixel is a valid target), `mse` as the pixel values themselves.
"""

from __future__ import annotations

from collections.abc import Mapping

import gymnasium as gym
import torch
import torch.nn.functional as F
from torch import nn

from .cnn import ConvTransposeStack
from .decoders import MLPDecoder
from .lidar_encoders import LidarImageEncoder

IMAGE_LOSSES = ("bce", "mse")


class LidarImageDecoder(nn.Module):
    """feat (..., F) -> {lidar_key: image (..., *raster.shape), other keys: symlog predictions}."""

    def __init__(
        self,
        feat_dim: int,
        obs_space: gym.spaces.Dict,
        encoder: LidarImageEncoder,
        image_loss: str,
        units: int,
        layers: int,
        norm: str,
        act: str,
        eps: float,
        outscale: float,
    ):
        super().__init__()
        if not isinstance(encoder, LidarImageEncoder):
            raise ValueError(
                "encoder/decoder=image needs a LiDAR image encoder (cnn_polar, cnn_bev, conv1d), "
                f"got {type(encoder).__name__}"
            )
        if image_loss not in IMAGE_LOSSES:
            raise ValueError(
                f"encoder.decoder.image_loss = {image_loss!r}: use one of {IMAGE_LOSSES}"
            )
        self.image_loss = image_loss
        self.lidar_key = encoder.lidar_key
        self.raster = encoder.raster
        c = encoder.conv
        self.image = ConvTransposeStack(
            feat_dim,
            encoder.raster.shape,
            c.depth,
            c.mults,
            c.kernel,
            c.stride,
            norm,
            act,
            eps,
            outscale,
        )
        others = encoder.vector_keys
        self.vector = (
            MLPDecoder(
                feat_dim, obs_space, encoder, units, layers, norm, act, eps, outscale, others
            )
            if others
            else None
        )
        self.keys = [self.lidar_key, *others]

    def forward(self, feat: torch.Tensor) -> dict[str, torch.Tensor]:
        lead = feat.shape[:-1]
        image = self.image(feat.reshape(-1, feat.shape[-1]))
        preds = {self.lidar_key: image.view(*lead, *image.shape[1:])}
        if self.vector is not None:
            preds.update(self.vector(feat))
        return preds

    def target(self, scan: torch.Tensor) -> torch.Tensor:
        """The raster of (..., L) scans, shaped (..., *raster.shape)."""
        lead = scan.shape[:-1]
        image = self.raster(scan.reshape(-1, scan.shape[-1]))
        return image.view(*lead, *image.shape[1:])

    def loss(
        self, preds: Mapping[str, torch.Tensor], obs: Mapping[str, torch.Tensor]
    ) -> dict[str, torch.Tensor]:
        """Per key, shaped like the batch dims: the image loss summed over the raster's pixels,
        the vector keys' symlog squared error summed over their dims."""
        pred = preds[self.lidar_key]
        target = self.target(obs[self.lidar_key])
        if self.image_loss == "bce":
            err = F.binary_cross_entropy_with_logits(pred.float(), target, reduction="none")
        else:
            err = (pred.float() - target).square()
        image_dims = tuple(range(-len(self.raster.shape), 0))
        losses = {self.lidar_key: err.sum(image_dims)}
        if self.vector is not None:
            losses.update(self.vector.loss(preds, obs))
        return losses
