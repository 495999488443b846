"""The README's worked examples: a new component is a class and a YAML file, nothing else.

Each test writes the class into a module of its own and the YAML into a config folder of its
own (on Hydra's search path, as a user's conf/ files would be), then runs it through the real
env or agent."""

import math
import textwrap

import numpy as np
import pytest
import torch

from f1exp.config import compose

HEADING_PENALTY = '''
import math

from f1exp.envs.rewards import RewardTerm


class HeadingPenalty(RewardTerm):
    """-|heading error| per second: face along the track."""

    def __call__(self, ctx):
        return -abs(ctx.heading_error) * ctx.dt
'''

HEADING_YAML = """
# conf/reward/heading.yaml: the progress reward plus a heading penalty
defaults:
  - progress
  - _self_
terms:
  heading:
    _target_: my_rewards.HeadingPenalty
    weight: 0.5
"""

SCAN_ONLY_ENCODER = '''
from torch import nn

from f1exp.dreamer.encoders import Encoder


class ScanOnly(Encoder):
    """One linear layer over the scan alone."""

    def __init__(self, obs_space, units, norm, act, eps, width):
        super().__init__(obs_space, units, norm, act, eps)
        self.keys = ["lidar"]
        self.net = nn.Sequential(nn.Linear(obs_space["lidar"].shape[0], width), nn.SiLU())
        self.out_dim = width

    def forward(self, obs):
        return self.net(obs["lidar"])
'''

SCAN_ONLY_YAML = """
# conf/encoder/scan_only.yaml
defaults:
  - decoder: scan
  - _self_
_target_: my_encoders.ScanOnly
_partial_: true
width: 48
"""


@pytest.fixture
def user_files(tmp_path, monkeypatch):
    """write(module, source, group, option, yaml) -> the search-path override for them."""
    conf = tmp_path / "conf"
    monkeypatch.syspath_prepend(str(tmp_path))

    def write(module: str, source: str, group: str, option: str, yaml: str) -> str:
        (tmp_path / f"{module}.py").write_text(textwrap.dedent(source))
        (conf / group).mkdir(parents=True, exist_ok=True)
        (conf / group / f"{option}.yaml").write_text(textwrap.dedent(yaml))
        return f"hydra.searchpath=[file://{conf}]"

    return write


def test_a_new_reward_term(user_files):
    from f1exp.envs.factory import build_env

    path = user_files("my_rewards", HEADING_PENALTY, "reward", "heading", HEADING_YAML)
    cfg = compose(["reward=heading", "track=oval", "sim=single_track", path])
    env = build_env(cfg)
    env.reset(seed=0, options={"pose": [0.0, -5.0, 0.3]})  # 0.3 rad off the track's heading
    _, reward, _, _, info = env.step(np.zeros(2, np.float32))
    terms = info["reward_terms"]
    assert set(terms) == {"progress", "collision", "action_rate", "heading"}
    assert terms["heading"] == pytest.approx(-0.5 * 0.3 * 0.04, rel=0.2)  # weighted, one step
    assert reward == pytest.approx(sum(terms.values()))
    env.close()


def test_a_new_encoder(user_files):
    import gymnasium as gym

    from f1exp.dreamer import build_agent
    from f1exp.sensors.observation import ObservationContract

    torch.set_num_threads(1)
    path = user_files("my_encoders", SCAN_ONLY_ENCODER, "encoder", "scan_only", SCAN_ONLY_YAML)
    cfg = compose(["encoder=scan_only", "model=size1m", path])
    space = ObservationContract.from_env(cfg.env).observation_space()
    torch.manual_seed(0)
    agent = build_agent(cfg, space, gym.spaces.Box(-1.0, 1.0, (2,), np.float32))
    assert type(agent.wm.encoder).__name__ == "ScanOnly" and agent.wm.encoder.out_dim == 48
    assert agent.wm.decoder.keys == ["lidar"]  # the decoder reconstructs what it reads
    B, T = 2, 8
    batch = {k: torch.rand(B, T, *s.shape) for k, s in space.spaces.items()}
    batch.update(action=torch.rand(B, T, 2) * 2 - 1, reward=torch.randn(B, T))
    batch.update(is_first=torch.zeros(B, T, dtype=torch.bool))
    batch.update(is_terminal=torch.zeros(B, T, dtype=torch.bool))
    metrics = agent.train_step(batch)
    assert math.isfinite(metrics["loss/world_model"]) and metrics["train/nonfinite_skips"] == 0
