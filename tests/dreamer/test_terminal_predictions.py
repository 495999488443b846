"""experiments/terminal_predictions.py: a full checkpoint's replay through its world model, the
replayed terminal steps apart from the others."""

import gymnasium as gym
import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from f1exp.checkpoint import CheckpointError, save_checkpoint
from f1exp.config import compose
from f1exp.dreamer.replay import Replay
from f1exp.learners.protocol import build_learner
from f1exp.sensors.observation import ObservationContract

ACT = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)


def full_checkpoint(tmp_path):
    """A smoke DreamerV3 learner's checkpoint.pt after 60 steps of 4 envs, every 7th step of
    each stream terminal with reward -100 (the rest +1)."""
    cfg = compose(["experiments=smoke", "agent=dreamer", "trainer.torch_threads=1",
                   "agent.replay.length=16", "agent.replay.batch=4"])  # fmt: skip
    contract = ObservationContract.from_env(cfg.env)
    space = contract.observation_space()
    learner = build_learner(cfg, space, ACT, "cpu")
    n, rng = int(cfg.trainer.num_envs), np.random.default_rng(0)
    for t in range(60):
        obs = {k: rng.uniform(0, 1, (n, *s.shape)).astype(np.float32)
               for k, s in space.spaces.items()}  # fmt: skip
        terminal = np.full(n, t % 7 == 6)
        learner.observe({**obs, "action": np.zeros((n, 2), np.float32),
                         "reward": np.where(terminal, -100.0, 1.0).astype(np.float32),
                         "is_first": np.full(n, t % 7 == 0), "is_terminal": terminal})  # fmt: skip
    path = tmp_path / "checkpoint.pt"
    config = OmegaConf.to_container(cfg, resolve=True)
    payload = {"config": config, "agent": learner.state_dict(), "counters": {}}
    payload.update(contract=contract.to_dict(), replay=learner.run_state())
    save_checkpoint(path, payload)
    return path, cfg, space


def test_terminal_steps_are_reported_apart_with_their_rewards(tmp_path, experiment_script):
    script = experiment_script("terminal_predictions")
    path, cfg, space = full_checkpoint(tmp_path)
    got = script.predictions(path, None, batches=3, seed=5)
    # the same batches, sampled independently from the saved replay with the same seed
    from f1exp.checkpoint import load_checkpoint

    replay = Replay.from_config(cfg.agent.replay, space, ACT, int(cfg.trainer.num_envs), 5)
    replay.load_state_dict(load_checkpoint(path)["replay"]["replay"])
    batches = [replay.sample("cpu") for _ in range(3)]
    terminal = torch.cat([torch.as_tensor(b["is_terminal"]).flatten() for b in batches])
    assert got["steps"] == 3 * 4 * 16 == terminal.numel()
    assert got["terminal"]["steps"] == int(terminal.sum()) > 0
    assert got["terminal"]["reward"] == pytest.approx(-100.0)
    assert got["other"]["reward"] == pytest.approx(1.0)
    for part in ("terminal", "other"):
        assert 0.0 <= got[part]["continue_prob"] <= 1.0
        assert np.isfinite(got[part]["predicted"])
    # --weights: the same weights from another file give the same figures
    assert script.predictions(path, path, batches=3, seed=5) == got
    assert "terminal" in script.table(got) and "continue" in script.table(got)


def test_a_weights_only_file_is_refused_with_what_to_pass(tmp_path, experiment_script):
    script = experiment_script("terminal_predictions")
    path, cfg, _ = full_checkpoint(tmp_path)
    from f1exp.checkpoint import load_checkpoint

    payload = load_checkpoint(path)
    del payload["replay"]
    save_checkpoint(tmp_path / "agent.pt", payload)
    with pytest.raises(CheckpointError, match="no replay.*checkpoint.pt"):
        script.predictions(tmp_path / "agent.pt", None, batches=1, seed=0)
