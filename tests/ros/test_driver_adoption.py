"""f1exp-drive drives a checkpoint under its own observation contract, as f1exp-eval does
(f1exp.evaluation.adoption): the node is built from the adopted config, and an override
against the checkpoint is refused before any transport starts."""

from __future__ import annotations

import pytest
from omegaconf import OmegaConf

from f1exp.checkpoint import save_checkpoint
from f1exp.config import compose
from f1exp.ros import drive


class Built(Exception):
    """Raised by the stand-in build_driver: the config it got is all this test needs."""


class NoTransport:
    def close(self) -> None:
        pass


@pytest.fixture
def checkpoint(tmp_path):
    """A checkpoint file of the 8 m/s generalist's contract (no weights: none are loaded)."""
    env = OmegaConf.to_container(compose(["experiments=generalist"]).env, resolve=True)
    path = tmp_path / "agent.pt"
    save_checkpoint(path, {"config": {"env": env}, "agent": {}, "counters": {}})
    return path


def test_the_node_is_built_under_the_checkpoints_contract(checkpoint, monkeypatch):
    seen = {}

    def build_driver(cfg, transport):
        seen["cfg"] = cfg
        raise Built

    monkeypatch.setattr(drive, "make_transport", lambda *args: NoTransport())
    monkeypatch.setattr(drive, "build_driver", build_driver)
    with pytest.raises(Built):
        drive.run_driver(compose(["agent=dreamer", f"checkpoint={checkpoint}"]))
    assert seen["cfg"].env.action.v_max == 8.0 and seen["cfg"].env.speed_scale == 8.0


def test_an_override_against_the_checkpoint_is_refused_before_the_transport(
    checkpoint, monkeypatch
):
    from f1exp.evaluation import adoption

    monkeypatch.setattr(adoption, "command_line_overrides", lambda: ["env.speed_scale=5.0"])
    monkeypatch.setattr(drive, "make_transport", lambda *args: pytest.fail("transport started"))
    with pytest.raises(ValueError, match=r"env\.speed_scale=5\.0.*fit it: env\.speed_scale=8\.0"):
        drive.run_driver(compose(["agent=dreamer", f"checkpoint={checkpoint}"]))
