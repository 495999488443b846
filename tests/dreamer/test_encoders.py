import math
import sys
import types

import pytest
import torch
from torch import nn

from f1exp.dreamer import build_agent
from f1exp.dreamer.encoders import Encoder, MLPEncoder
from f1exp.dreamer.transforms import symlog


def test_mlp_encoder_reads_symlog_of_all_vector_keys(space):
    enc = MLPEncoder(space, 32, "rms", "silu", 1e-4, layers=3, symlog=True, keys=None)
    assert enc.keys == ["lidar", "prev_action", "speed", "steering"] and enc.out_dim == 32
    obs = {k: torch.rand(5, *s.shape) * 50 for k, s in space.spaces.items()}
    x = torch.cat([obs[k] for k in enc.keys], -1)
    assert torch.allclose(enc(obs), enc.mlp(symlog(x)))
    with pytest.raises(KeyError, match="encoder.keys"):
        MLPEncoder(space, 32, "rms", "silu", 1e-4, layers=3, symlog=True, keys=["camera"])


class LidarOnly(Encoder):
    """A user's encoder: the scan alone through one linear layer."""

    def __init__(self, obs_space, units, norm, act, eps, width):
        super().__init__(obs_space, units, norm, act, eps)
        self.keys = ["lidar"]
        self.net = nn.Linear(obs_space["lidar"].shape[0], width)
        self.out_dim = width

    def forward(self, obs):
        return self.net(obs["lidar"])


@pytest.fixture
def user_module(monkeypatch):
    """LidarOnly in an importable module of its own, as a user's package would hold it."""
    module = types.ModuleType("user_encoders")
    module.LidarOnly = LidarOnly
    monkeypatch.setitem(sys.modules, "user_encoders", module)
    return "user_encoders.LidarOnly"


def test_a_new_encoder_plugs_in_by_its_target(space, helpers, user_module):
    cfg = helpers.make_cfg()
    decoder = cfg.encoder.decoder
    cfg.encoder = {"_target_": user_module, "_partial_": True, "width": 24, "decoder": decoder}
    torch.manual_seed(0)
    agent = build_agent(cfg, space, helpers.act_space)
    assert isinstance(agent.wm.encoder, LidarOnly) and agent.wm.encoder.out_dim == 24
    # The decoder reconstructs what the encoder reads: the scan alone.
    assert agent.wm.decoder.keys == ["lidar"]
    metrics = agent.train_step(helpers.random_batch(space, 2, 8))
    assert math.isfinite(metrics["loss/world_model"])
    cfg.encoder = {"_target_": user_module, "_partial_": True, "depth": 3, "decoder": decoder}
    with pytest.raises(TypeError, match="user_encoders.LidarOnly"):
        build_agent(cfg, space, helpers.act_space)


def test_an_encoder_target_that_builds_no_encoder_is_refused(space, helpers):
    cfg = helpers.make_cfg()
    cfg.encoder = {"_target_": "torch.nn.Identity", "_partial_": True, "decoder": {}}
    with pytest.raises(TypeError):
        build_agent(cfg, space, helpers.act_space)
