"""The LiDAR image encoders (encoder=cnn_polar | cnn_bev | conv1d): shapes, gradient flow,
the decoder choice, config errors, and a train_step with each on the tiny model."""

import math
from pathlib import Path

import pytest
import torch
from omegaconf import OmegaConf

from f1exp.config import compose
from f1exp.dreamer import build_agent
from f1exp.dreamer.decoders import MLPDecoder
from f1exp.dreamer.encoders import build_encoder
from f1exp.dreamer.lidar_decoders import LidarImageDecoder
from f1exp.dreamer.settings import node, settings
from f1exp.dreamer.transforms import symlog

CONF = Path(__file__).resolve().parents[2] / "conf"
IMAGE_ENCODERS = ["cnn_polar", "cnn_bev", "conv1d"]
TINY_DEPTH = 2  # model.cnn_depth of the tests: channels 4, 8, 16, 32 with mults 2, 4, 8, 16
# Token widths by hand: last stage 32 channels x the final grid, plus enc_units 16 of the MLP.
# cnn_polar 64 x 108 (kernel 4, stride 2, pad 1): 32 x 54, 16 x 27, 8 x 13, 4 x 6.
# cnn_bev 64 x 64: 4 x 4. conv1d 108 beams (kernel 5, pad 2): 54, 27, 14, 7.
TOKENS = {"cnn_polar": 32 * 4 * 6 + 16, "cnn_bev": 32 * 4 * 4 + 16, "conv1d": 32 * 7 + 16}
RASTER = {"cnn_polar": (1, 64, 108), "cnn_bev": (1, 64, 64), "conv1d": (1, 108)}


def root_cfg(helpers, encoder: str, decoder: str = "scan", **decoder_settings):
    """Tiny model, the default env, encoder=<encoder> with encoder/decoder=<decoder>."""
    cfg = helpers.make_cfg({**helpers.tiny_model, "cnn_depth": TINY_DEPTH}, encoder=encoder)
    cfg.encoder.decoder = compose(
        [f"encoder={encoder}", f"encoder/decoder={decoder}"]
    ).encoder.decoder
    for key, value in decoder_settings.items():
        cfg.encoder.decoder[key] = value
    return cfg


def make_encoder(helpers, space, encoder: str):
    cfg = root_cfg(helpers, encoder)
    agent, model = settings(cfg, "agent"), settings(cfg, "model")
    return build_encoder(
        node(cfg, "encoder"), space, model.enc_units, agent.norm, agent.act, agent.norm_eps
    )


@pytest.mark.parametrize("name", IMAGE_ENCODERS)
def test_tokens_are_the_cnn_features_then_the_mlp_of_the_other_keys(name, space, helpers):
    torch.manual_seed(0)
    enc = make_encoder(helpers, space, name)
    assert enc.keys == ["lidar", "prev_action", "speed", "steering"]
    assert enc.out_dim == TOKENS[name] and enc.raster.shape == RASTER[name]
    obs = {k: torch.rand(5, *s.shape) * 2 for k, s in space.spaces.items()}
    obs["lidar"] = torch.rand(5, 108)
    out = enc(obs)
    assert out.shape == (5, TOKENS[name])
    conv = enc.conv(enc.raster(obs["lidar"]))
    vec = torch.cat([obs[k] for k in ("prev_action", "speed", "steering")], -1)
    torch.testing.assert_close(out, torch.cat([conv, enc.mlp(symlog(vec))], -1))
    # The CNN part sees the scan: another scan, other features.
    obs["lidar"] = torch.rand(5, 108)
    assert not torch.allclose(enc(obs)[:, : enc.conv.out_dim], conv)


@pytest.mark.parametrize("name", IMAGE_ENCODERS)
def test_gradients_reach_every_encoder_parameter_but_not_the_raster(name, space, helpers):
    torch.manual_seed(0)
    enc = make_encoder(helpers, space, name)
    obs = {k: torch.rand(4, *s.shape, requires_grad=True) for k, s in space.spaces.items()}
    out = enc(obs)
    (out * torch.randn_like(out)).sum().backward()
    for pname, p in enc.named_parameters():
        assert p.grad is not None and p.grad.abs().sum() > 0, pname
    assert obs["lidar"].grad is None  # the conversion is outside the graph
    assert obs["speed"].grad.abs().sum() > 0


def test_cnn_depth_follows_the_size_preset(space):
    for preset, depth in [("cpu", 4), ("size1m", 4), ("size12m", 16)]:
        cfg = compose(["encoder=cnn_polar", f"model={preset}"])
        agent, model, enc = settings(cfg, "agent"), settings(cfg, "model"), node(cfg, "encoder")
        assert enc["cnn"]["depth"] == model.cnn_depth == depth
        encoder = build_encoder(enc, space, model.enc_units, agent.norm, agent.act, agent.norm_eps)
        convs = [m for m in encoder.conv.net if isinstance(m, torch.nn.Conv2d)]
        assert [c.out_channels for c in convs] == [2 * depth, 4 * depth, 8 * depth, 16 * depth]
        assert [c.kernel_size for c in convs] == [(4, 4)] * 4 and convs[0].stride == (2, 2)


@pytest.mark.parametrize("name", ["mlp", *IMAGE_ENCODERS])
def test_a_train_step_runs_with_each_encoder(name, space, helpers):
    torch.manual_seed(0)
    cfg = root_cfg(helpers, name) if name != "mlp" else helpers.make_cfg()
    agent = build_agent(cfg, space, helpers.act_space)
    assert isinstance(agent.wm.decoder, MLPDecoder)  # the recommended default: decode the scan
    metrics = agent.train_step(helpers.random_batch(space, 2, 8))
    assert math.isfinite(metrics["loss/world_model"]) and metrics["train/nonfinite_skips"] == 0
    assert metrics["loss/decoder_lidar"] > 0


@pytest.mark.parametrize(("name", "loss"), [("cnn_polar", "bce"), ("cnn_bev", "mse"),
                                            ("conv1d", "bce")])  # fmt: skip
def test_a_train_step_runs_with_the_image_decoder(name, loss, space, helpers):
    torch.manual_seed(0)
    agent = build_agent(root_cfg(helpers, name, decoder="image", image_loss=loss), space,
                        helpers.act_space)  # fmt: skip
    assert isinstance(agent.wm.decoder, LidarImageDecoder)
    batch = helpers.random_batch(space, 2, 8)
    feat = torch.zeros(2, 8, agent.wm.rssm.feat_dim)
    preds = agent.wm.decoder(feat)
    assert preds["lidar"].shape == (2, 8, *RASTER[name])
    assert preds["speed"].shape == (2, 8, 1)
    metrics = agent.train_step(batch)
    assert math.isfinite(metrics["loss/decoder_lidar"]) and metrics["train/nonfinite_skips"] == 0


def test_image_losses_match_their_closed_forms(space, helpers):
    pixels = 64 * 108
    batch = {k: torch.rand(3, *s.shape) for k, s in space.spaces.items()}
    for loss, offset, per_pixel in [("mse", 0.1, 0.01), ("bce", None, math.log(2.0))]:
        cfg = root_cfg(helpers, "cnn_polar", decoder="image", image_loss=loss)
        decoder = build_agent(cfg, space, helpers.act_space).wm.decoder
        target = decoder.target(batch["lidar"])
        # mse: a prediction off by 0.1 everywhere; bce: logits 0 (p = 0.5) for every pixel,
        # -(t ln 0.5 + (1 - t) ln 0.5) = ln 2 whatever the target t.
        pred = target + offset if offset is not None else torch.zeros_like(target)
        preds = {k: symlog(v) for k, v in batch.items() if k != "lidar"}
        preds["lidar"] = pred
        losses = decoder.loss(preds, batch)
        torch.testing.assert_close(losses["lidar"], torch.full((3,), per_pixel * pixels))
        assert torch.allclose(losses["speed"], torch.zeros(3))


def test_config_errors_name_the_key(space, helpers):
    cfg = root_cfg(helpers, "cnn_bev")
    cfg.env.lidar.downsample = 20  # 54 observed beams, but the observation has 108
    with pytest.raises(ValueError, match="env.lidar.downsample"):
        build_agent(cfg, space, helpers.act_space)
    with pytest.raises(ValueError, match="image_loss"):
        build_agent(
            root_cfg(helpers, "cnn_bev", "image", image_loss="l1"), space, helpers.act_space
        )
    with pytest.raises(Exception, match="encoder/decoder"):
        compose(["encoder/decoder=pixels"])
    cfg = helpers.make_cfg()
    cfg.encoder.decoder = compose(["encoder=cnn_bev", "encoder/decoder=image"]).encoder.decoder
    with pytest.raises(ValueError, match="LiDAR image encoder"):
        build_agent(cfg, space, helpers.act_space)
    cfg = root_cfg(helpers, "cnn_polar")
    del cfg["env"]
    with pytest.raises(Exception, match=r"env\.lidar"):
        build_agent(cfg, space, helpers.act_space)
    cfg = root_cfg(helpers, "cnn_polar")
    cfg.encoder.image.radius = 3.0
    with pytest.raises(TypeError, match="PolarCNNEncoder.*radius"):
        build_agent(cfg, space, helpers.act_space)


def test_a_checkpointed_config_rebuilds_the_same_image_encoder_agent(space, helpers):
    """A checkpoint stores the resolved config (training/checkpoint.py): without the env and
    model nodes' interpolations, the agent it rebuilds must load the weights and act alike."""
    torch.manual_seed(0)
    cfg = root_cfg(helpers, "cnn_bev", decoder="image", image_loss="bce")
    agent = build_agent(cfg, space, helpers.act_space)
    saved = OmegaConf.create(OmegaConf.to_container(cfg, resolve=True))
    torch.manual_seed(1)
    rebuilt = build_agent(saved, space, helpers.act_space)
    rebuilt.load_state_dict(agent.state_dict())
    obs = {k: torch.rand(1, *s.shape) for k, s in space.spaces.items()}
    first = torch.ones(1, dtype=torch.bool)
    outputs = []
    for a in (agent, rebuilt):
        torch.manual_seed(2)
        action, state = a.policy(obs, a.initial_state(1), first, explore=False)
        outputs.append((action, state.deter))
    torch.testing.assert_close(outputs[0], outputs[1])
