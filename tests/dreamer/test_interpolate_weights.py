"""experiments/interpolate_weights.py: theta = (1 - alpha) theta_A + alpha theta_B, checked on
hand-made checkpoints, and the result drives as a DreamerV3 policy."""

import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from f1exp.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from f1exp.config import compose
from f1exp.learners.protocol import build_learner
from f1exp.sensors.observation import ObservationContract


def checkpoint(path, modules, contract=None):
    payload = {"config": {"seed": 0}, "counters": {"step": 7},
               "agent": {"modules": modules, "updates": 3},
               "contract": contract or {"lidar": {"beams": 1080}},
               "evaluation": {"mean_progress": 1.0}}  # fmt: skip
    save_checkpoint(path, payload)
    return path


def test_the_weights_lie_alpha_of_the_way_and_the_rest_is_b_s(tmp_path, experiment_script):
    script = experiment_script("interpolate_weights")
    a = checkpoint(tmp_path / "a.pt", {"w": torch.tensor([0.0, 2.0]), "n": torch.tensor([3])})
    b = checkpoint(tmp_path / "b.pt", {"w": torch.tensor([4.0, -2.0]), "n": torch.tensor([3])})
    for alpha, want in ((0.0, [0.0, 2.0]), (0.25, [1.0, 1.0]), (1.0, [4.0, -2.0])):
        out = script.interpolate(a, b, alpha)
        assert out["agent"]["modules"]["w"].tolist() == want
        assert out["agent"]["modules"]["n"].tolist() == [3]  # not floating: kept, equal in both
        assert out["interpolated"] == {"a": str(a), "b": str(b), "alpha": alpha}
        assert "evaluation" not in out and out["counters"] == {"step": 7}
    with pytest.raises(ValueError, match=r"--alpha must lie in \[0, 1\]"):
        script.interpolate(a, b, 1.5)


@pytest.mark.parametrize(
    ("modules", "contract", "match"),
    [
        ({"w": torch.zeros(3), "n": torch.tensor([3])}, None, r"w: \(2,\)"),
        ({"w": torch.zeros(2)}, None, r"different modules \(\['n'\]\)"),
        ({"w": torch.zeros(2), "n": torch.tensor([4])}, None, "differs between"),
        ({"w": torch.zeros(2), "n": torch.tensor([3])}, {"lidar": {"beams": 540}}, "contracts"),
    ],
)
def test_checkpoints_that_do_not_match_are_refused(
    tmp_path, experiment_script, modules, contract, match
):
    script = experiment_script("interpolate_weights")
    a = checkpoint(tmp_path / "a.pt", {"w": torch.zeros(2), "n": torch.tensor([3])})
    b = checkpoint(tmp_path / "b.pt", modules, contract)
    with pytest.raises(CheckpointError, match=match):
        script.interpolate(a, b, 0.5)


def test_an_interpolated_dreamer_checkpoint_loads_and_drives(tmp_path, experiment_script):
    from f1exp.agents.build import policy_context
    from f1exp.dreamer.policy import DreamerPolicy

    cfg = compose(["experiments=smoke", "agent=dreamer", "trainer.torch_threads=1"])
    contract = ObservationContract.from_env(cfg.env)
    config = OmegaConf.to_container(cfg, resolve=True)
    paths = []
    for seed in (0, 1):
        torch.manual_seed(seed)
        learner = build_learner(cfg, contract.observation_space(), _actions(), "cpu")
        path = tmp_path / f"{seed}.pt"
        save_checkpoint(path, {"config": config, "agent": learner.state_dict(),
                               "counters": {}, "contract": contract.to_dict()})  # fmt: skip
        paths.append(path)
    script = experiment_script("interpolate_weights")
    out = tmp_path / "mid.pt"
    save_checkpoint(out, script.interpolate(*paths, 0.5))
    mid = load_checkpoint(out)["agent"]["modules"]
    ends = [load_checkpoint(p)["agent"]["modules"] for p in paths]
    key = "ac.actor.out.weight"
    torch.testing.assert_close(mid[key], 0.5 * (ends[0][key] + ends[1][key]))
    policy = DreamerPolicy.from_checkpoint(policy_context(cfg), path=out, frozen=False)
    obs = {k: np.zeros(s.shape, np.float32) for k, s in contract.observation_space().items()}
    action = policy.act(obs)
    assert action.shape == (2,) and np.all(np.abs(action) <= 1.0)


def _actions():
    import gymnasium as gym

    return gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
