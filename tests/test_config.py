"""Every option of every config group composes, and the objects it names instantiate."""

from pathlib import Path

import pytest
from hydra.utils import instantiate

from f1exp.config import CONF_DIR, compose

GROUPS = sorted(p.name for p in CONF_DIR.iterdir() if p.is_dir() and p.name != "hydra")
SHARED = Path(__file__).resolve().parents[2] / "shared" / "tracks" / "f1tenth_racetracks"
SPIELBERG = SHARED / "Spielberg_centerline.csv"
# Options that need a value the user must give.
EXTRA = {("track", "csv"): [f"track.path={SPIELBERG}"]}
NEEDS_SHARED = {("track", "csv")}


def options():
    for group in GROUPS:
        for f in sorted((CONF_DIR / group).glob("*.yaml")):
            yield group, f.stem


@pytest.mark.parametrize(("group", "option"), list(options()))
def test_option_composes_and_instantiates(group, option):
    if (group, option) in NEEDS_SHARED and not SHARED.is_dir():
        pytest.skip(f"{SHARED} absent: the csv track option needs a real circuit file")
    cfg = compose([f"{group}={option}", *EXTRA.get((group, option), [])])
    assert cfg[group] is not None
    if group in ("track", "sim", "env", "reward", "vehicle"):
        from f1exp.envs.factory import build_env

        if group == "sim" and option == "ros":
            pytest.skip("sim=ros needs a running simulator; tested in tests/ros")
        env = build_env(cfg)
        obs, info = env.reset(seed=0)
        assert env.observation_space.contains(obs)
        env.close()
    elif group in ("agent",) and option == "ftg":
        from f1exp.drivers import build_policy
        from f1exp.sensors.observation import observation_space

        space = observation_space(cfg.env.lidar.beams, cfg.env.lidar.downsample)
        build_policy(cfg, space)
    elif group in ("model", "encoder", "agent"):
        import torch

        from f1exp.dreamer import build_agent
        from f1exp.sensors.observation import observation_space

        torch.set_num_threads(1)
        import gymnasium as gym
        import numpy as np

        space = observation_space(cfg.env.lidar.beams, cfg.env.lidar.downsample)
        act = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
        agent = build_agent(cfg, space, act, torch.device("cpu"))
        assert sum(p.numel() for p in agent.parameters()) > 0
    elif "_target_" in cfg[group]:
        instantiate(cfg[group])


def test_experiments_and_sweeps_are_on_the_search_path():
    cfg = compose(["experiments=smoke"])
    assert cfg.trainer.steps < 5000


def test_invalid_option_names_the_group():
    from hydra.errors import MissingConfigException

    with pytest.raises(MissingConfigException, match="track"):
        compose(["track=nonexistent"])
