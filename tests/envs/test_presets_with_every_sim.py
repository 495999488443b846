"""Every experiment preset composes and builds its env with every local simulator.

A preset that sets a backend's own keys under `sim.` breaks the other backend (MujocoBackend got
`kinematic_below`); backend-specific tuning goes under `sim_tuning.<backend>`, which only that
backend's config reads. sim=ros is left out: its backend connects to a running ROS 2 simulator
when it is built (tests/ros runs it against the bridge).
"""

from pathlib import Path

import numpy as np
import pytest

from f1exp.config import compose
from f1exp.envs.factory import build_env

PRESETS = sorted(p.stem for p in (Path(__file__).parents[2] / "experiments").glob("*.yaml"))
SIMS = ("mujoco", "single_track")
# A preset whose track is "each circuit in turn" (the leaderboard) gets one to build with.
ONE_CIRCUIT = ["track.name=Spielberg"]


def preset_config(preset: str, sim: str):
    overrides = [f"experiments={preset}", f"sim={sim}"]
    cfg = compose(overrides)
    if cfg.track.get("name") == "each":
        cfg = compose([*overrides, *ONE_CIRCUIT])
    return cfg


def test_there_are_presets():
    assert {"generalist", "leaderboard", "smoke", "specialist"} <= set(PRESETS)


@pytest.mark.parametrize("sim", SIMS)
@pytest.mark.parametrize("preset", PRESETS)
def test_preset_builds_its_env_with_each_sim(preset, sim, request):
    cfg = preset_config(preset, sim)
    if "folder" in cfg.track:  # a real circuit: skipped where the circuits are absent
        request.getfixturevalue("real_tracks")
    env = build_env(cfg)
    try:
        obs, info = env.reset(seed=0)  # a randomised preset draws its car here (set_vehicle)
        obs, *_ = env.step(np.zeros(2, dtype=np.float32))
        assert env.observation_space.contains(obs)
    finally:
        env.close()


@pytest.mark.parametrize("preset", PRESETS)
def test_sim_tuning_names_keys_its_backend_has(preset):
    """A misspelt tuning key would be ignored silently: each must be one its backend reads."""
    tuning = compose([f"experiments={preset}"]).get("sim_tuning") or {}
    for backend, keys in tuning.items():
        assert backend in SIMS, f"experiments/{preset}.yaml: sim_tuning.{backend}: no such sim"
        own = compose([f"sim={backend}"]).sim
        unknown = sorted(set(keys) - set(own))
        assert not unknown, (
            f"experiments/{preset}.yaml: sim_tuning.{backend}.{unknown}: not keys of sim={backend}"
        )
        tuned = compose([f"experiments={preset}", f"sim={backend}"]).sim
        for key, value in keys.items():
            assert tuned[key] == value, f"sim={backend} does not read sim_tuning.{backend}.{key}"
