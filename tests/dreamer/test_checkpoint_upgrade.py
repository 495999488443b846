"""Checkpoints written before encoders and learners were chosen by `_target_` still load."""

import pytest
import torch
from omegaconf import OmegaConf

from f1exp.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from f1exp.dreamer import build_agent


def old_style(cfg, encoder_name: str, decoder: dict | None) -> dict:
    """The saved config as f1exp wrote it before: `encoder.name`, `encoder.decoder.target`,
    no agent.learner, no agent.actor_input_grad, agent.compile_after, agent.compile_mlps,
    agent.compute_world_model or agent.rssm.batched_weight_grad."""
    old = OmegaConf.to_container(cfg, resolve=True)
    added = ("actor_input_grad", "compile_after", "compile_mlps", "compute_world_model")
    for key in ("learner", "policy", *added):
        old["agent"].pop(key)
    old["agent"]["rssm"].pop("batched_weight_grad")
    enc = {k: v for k, v in old["encoder"].items() if k not in ("_target_", "_partial_", "decoder")}
    old["encoder"] = {"name": encoder_name, **enc, **({"decoder": decoder} if decoder else {})}
    return old


@pytest.mark.parametrize(
    ("encoder", "decoder", "decoder_class"),
    [
        ("mlp", None, "MLPDecoder"),
        ("cnn_polar", {"target": "image", "image_loss": "mse"}, "LidarImageDecoder"),
    ],
)
def test_an_old_checkpoint_loads_into_the_same_agent(
    space, helpers, tmp_path, encoder, decoder, decoder_class
):
    cfg = helpers.make_cfg({**helpers.tiny_model, "cnn_depth": 2}, encoder=encoder)
    if decoder:  # today's spelling of the same decoder
        target = "f1exp.dreamer.lidar_decoders.LidarImageDecoder"
        cfg.encoder.decoder = {"_target_": target, "_partial_": True, "image_loss": "mse"}
    torch.manual_seed(0)
    agent = build_agent(cfg, space, helpers.act_space)
    path = tmp_path / "old.pt"
    old = old_style(cfg, encoder, decoder)
    save_checkpoint(path, {"config": old, "agent": agent.state_dict(), "counters": {}})
    payload = load_checkpoint(path)
    saved = payload["config"]
    assert saved["agent"]["actor_input_grad"] is True  # how the old runs trained
    assert saved["agent"]["compile_after"] == 0 and saved["agent"]["compile_mlps"] is False
    assert saved["agent"]["compute_world_model"] is False
    assert saved["agent"]["rssm"]["batched_weight_grad"] is True
    rebuilt = build_agent(OmegaConf.create(saved), space, helpers.act_space)
    assert type(rebuilt.wm.decoder).__name__ == decoder_class
    if decoder:
        assert rebuilt.wm.decoder.image_loss == "mse"
    rebuilt.load_state_dict(payload["agent"])
    for a, b in zip(agent.modules.parameters(), rebuilt.modules.parameters(), strict=True):
        assert torch.equal(a, b)


def test_an_unknown_old_encoder_is_a_clear_error(space, helpers, tmp_path):
    cfg = helpers.make_cfg()
    agent = build_agent(cfg, space, helpers.act_space)
    old = old_style(cfg, "transformer", None)
    save_checkpoint(tmp_path / "x.pt", {"config": old, "agent": agent.state_dict(), "counters": {}})
    with pytest.raises(CheckpointError, match="transformer"):
        load_checkpoint(tmp_path / "x.pt")
