"""f1exp-drive builds its policy on `device=` (not always on the CPU)."""

import gymnasium as gym
import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from f1exp.checkpoint import save_checkpoint
from f1exp.config import compose
from f1exp.dreamer import build_agent
from f1exp.ros.drive import build_driver
from f1exp.sensors.observation import ObservationContract


@pytest.fixture
def untrained(tmp_path):
    torch.set_num_threads(1)
    cfg = compose(["agent=dreamer", "model=size1m"])
    space = ObservationContract.from_env(cfg.env).observation_space()
    agent = build_agent(cfg, space, gym.spaces.Box(-1, 1, (2,), np.float32))
    path = tmp_path / "agent.pt"
    config = OmegaConf.to_container(cfg, resolve=True)
    save_checkpoint(path, {"config": config, "agent": agent.state_dict(), "counters": {}})
    return path


def test_the_driver_loads_its_agent_on_the_configured_device(untrained, memory_transport):
    cfg = compose(["agent=dreamer", "model=size1m", f"checkpoint={untrained}", "device=cpu"])
    node = build_driver(cfg, memory_transport)
    assert {p.device.type for p in node.policy.agent.parameters()} == {"cpu"}
    if not torch.cuda.is_available():  # passed on, not ignored: here it cannot be honoured
        cfg = compose(["agent=dreamer", "model=size1m", f"checkpoint={untrained}", "device=cuda"])
        with pytest.raises(Exception, match="CUDA"):
            build_driver(cfg, memory_transport)
