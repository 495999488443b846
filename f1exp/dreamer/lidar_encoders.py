"""Encoders that see the LiDAR scan as an image: `encoder=cnn_polar | cnn_bev | conv1d`.

Each rasterises the 1-D scan (key `lidar_key`) in torch without gradients (lidar_images.py),
runs the DreamerV3 CNN over it (cnn.py) and concatenates the flattened features with the
reference vector encoder's embedding of the other 1-D keys (symlog, `layers` x (Linear, Norm,
SiLU) of model.enc_units), as the reference Encoder concatenates its CNN and MLP outputs.

Config (conf/encoder/<name>.yaml): `lidar: ${env.lidar}` gives the beam geometry, `image` the
raster's settings, `cnn` the stack (`depth: ${model.cnn_depth}` scales it with the size preset),
`vector` the MLP over the other keys; the node's `decoder` (conf/encoder/decoder/) is what the
world model reconstructs, not an encoder argument.
"""

from __future__ import annotations

from collections.abc import Mapping

import gymnasium as gym
import torch

from f1exp.sensors.observation import ObservedScan

from .cnn import ConvStack
from .encoders import Encoder, vector_keys
from .lidar_images import BirdsEyeGrid, PolarImage, ScanProfile, ScanRaster
from .nets import MLP
from .transforms import symlog


class LidarImageEncoder(Encoder):
    """raster(scan) -> ConvStack -> flatten, concatenated with MLP(symlog(other keys))."""

    def __init__(
        self,
        obs_space: gym.spaces.Dict,
        units: int,
        norm: str,
        act: str,
        eps: float,
        raster: ScanRaster,
        lidar_key: str,
        cnn: Mapping,
        vector: Mapping,
    ):
        super().__init__(obs_space, units, norm, act, eps)
        if lidar_key not in obs_space.spaces:
            raise KeyError(
                f"encoder.lidar_key: {lidar_key!r} is not an observation key "
                f"({sorted(obs_space.spaces)})"
            )
        beams = raster.geometry.observed_beams
        if obs_space[lidar_key].shape != (beams,):
            raise ValueError(
                f"observation {lidar_key!r} has shape {obs_space[lidar_key].shape}, but "
                f"env.lidar.beams / env.lidar.downsample = {beams} (encoder.lidar)"
            )
        self.lidar_key = lidar_key
        self.raster = raster
        self.conv = ConvStack(raster.shape, norm=norm, act=act, eps=eps, **cnn)
        layers, use_symlog, keys = _vector_settings(vector)
        if keys is not None and lidar_key in keys:
            raise ValueError(f"encoder.vector.keys must not hold the lidar key {lidar_key!r}")
        others = [k for k in vector_keys(obs_space, keys) if k != lidar_key]
        self.vector_keys = others
        self.symlog = use_symlog
        inp = sum(obs_space[k].shape[0] for k in others)
        self.mlp = MLP(inp, units, layers, norm, act, eps) if others else None
        self.keys = [lidar_key, *others]
        self.out_dim = self.conv.out_dim + (units if others else 0)

    def forward(self, obs: Mapping[str, torch.Tensor]) -> torch.Tensor:
        parts = [self.conv(self.raster(obs[self.lidar_key]))]
        if self.mlp is not None:
            x = torch.cat([obs[k] for k in self.vector_keys], -1)
            parts.append(self.mlp(symlog(x) if self.symlog else x))
        return torch.cat(parts, -1)


def _vector_settings(vector: Mapping):
    expected = {"layers", "symlog", "keys"}
    if set(vector) != expected:
        raise KeyError(f"encoder.vector needs exactly {sorted(expected)}, got {sorted(vector)}")
    if vector["layers"] < 1:
        raise ValueError(f"encoder.vector.layers must be >= 1, got {vector['layers']}")
    return int(vector["layers"]), bool(vector["symlog"]), vector["keys"]


class PolarCNNEncoder(LidarImageEncoder):
    """CNN over the polar range image (range bins x beams)."""

    def __init__(self, obs_space, units, norm, act, eps, lidar, lidar_key, image, cnn, vector):
        raster = PolarImage(ObservedScan.from_lidar(lidar, "encoder.lidar"), **image)
        super().__init__(obs_space, units, norm, act, eps, raster, lidar_key, cnn, vector)


class BirdsEyeCNNEncoder(LidarImageEncoder):
    """CNN over the bird's-eye occupancy grid."""

    def __init__(self, obs_space, units, norm, act, eps, lidar, lidar_key, image, cnn, vector):
        raster = BirdsEyeGrid(ObservedScan.from_lidar(lidar, "encoder.lidar"), **image)
        super().__init__(obs_space, units, norm, act, eps, raster, lidar_key, cnn, vector)


class ScanConv1dEncoder(LidarImageEncoder):
    """1-D CNN over the beams of the scan itself (neighbouring beams share filters)."""

    def __init__(self, obs_space, units, norm, act, eps, lidar, lidar_key, cnn, vector):
        raster = ScanProfile(ObservedScan.from_lidar(lidar, "encoder.lidar"))
        super().__init__(obs_space, units, norm, act, eps, raster, lidar_key, cnn, vector)
