import math

import pytest
import torch
from torch import nn

from f1exp.dreamer import build_agent
from f1exp.dreamer.encoders import ENCODERS, Encoder, MLPEncoder, register_encoder
from f1exp.dreamer.transforms import symlog


def test_mlp_encoder_reads_symlog_of_all_vector_keys(space):
    enc = MLPEncoder(space, 32, "rms", "silu", 1e-4, layers=3, symlog=True, keys=None)
    assert enc.keys == ["lidar", "prev_action", "speed", "steering"] and enc.out_dim == 32
    obs = {k: torch.rand(5, *s.shape) * 50 for k, s in space.spaces.items()}
    x = torch.cat([obs[k] for k in enc.keys], -1)
    assert torch.allclose(enc(obs), enc.mlp(symlog(x)))
    with pytest.raises(KeyError, match="encoder.keys"):
        MLPEncoder(space, 32, "rms", "silu", 1e-4, layers=3, symlog=True, keys=["camera"])


def test_a_new_encoder_plugs_in_through_the_config_group(space, helpers):
    @register_encoder("test_lidar_only")
    class LidarOnly(Encoder):  # stands in for a future CNN over a rasterised scan
        def __init__(self, obs_space, units, norm, act, eps, width):
            super().__init__(obs_space, units, norm, act, eps)
            self.keys = ["lidar"]
            self.net = nn.Linear(obs_space["lidar"].shape[0], width)
            self.out_dim = width

        def forward(self, obs):
            return self.net(obs["lidar"])

    try:
        cfg = helpers.make_cfg()
        cfg.encoder = {"name": "test_lidar_only", "width": 24}
        torch.manual_seed(0)
        agent = build_agent(cfg, space, helpers.act_space)
        assert isinstance(agent.wm.encoder, LidarOnly) and agent.wm.encoder.out_dim == 24
        metrics = agent.train_step(helpers.random_batch(space, 2, 8))
        assert math.isfinite(metrics["loss/world_model"])
        cfg.encoder = {"name": "test_lidar_only", "depth": 3}
        with pytest.raises(TypeError, match="test_lidar_only"):
            build_agent(cfg, space, helpers.act_space)
    finally:
        ENCODERS.pop("test_lidar_only")
