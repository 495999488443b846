"""Every option of every config group (nested groups too) composes, and the objects it names
instantiate and work."""

import os
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
from hydra.utils import instantiate

from f1exp.config import CONF_DIR, compose

SHARED = Path(__file__).resolve().parents[2] / "shared" / "tracks" / "f1tenth_racetracks"
SPIELBERG = SHARED / "Spielberg_centerline.csv"
# Options that need a value the user must give, or a partner option to make sense.
EXTRA = {
    ("track", "csv"): [f"track.path={SPIELBERG}"],
    ("track", "circuit"): ["track.name=Spielberg", f"track.folder={SHARED}"],
    ("encoder/decoder", "image"): ["encoder=cnn_polar"],
}
NEEDS_SHARED = {("track", "csv"), ("track", "circuit")}
# Hand-written drivers: built from their config alone (learned agents need a checkpoint: their
# learner is built instead).
DRIVERS = ("ftg", "ftg_traffic", "wall_follow", "pure_pursuit", "pure_pursuit_traffic")
# Nested groups merged into their parent's node are overridden with their package.
OVERRIDE = {"track/geometry": "track/geometry@track"}


def options():
    for folder in sorted(p for p in CONF_DIR.rglob("*") if p.is_dir()):
        group = folder.relative_to(CONF_DIR).as_posix()
        if group.split("/")[0] == "hydra":
            continue
        for f in sorted(folder.glob("*.yaml")):
            yield group, f.stem


def space(cfg):
    from f1exp.sensors.observation import ObservationContract

    return ObservationContract.from_env(cfg.env).observation_space()


@pytest.mark.parametrize(("group", "option"), list(options()))
def test_option_composes_and_instantiates(group, option, tmp_path):
    if (group, option) in NEEDS_SHARED and not SHARED.is_dir():
        pytest.skip(f"{SHARED} absent: the {option} track option needs a real circuit file")
    key = OVERRIDE.get(group, group)
    cfg = compose([f"{key}={option}", *EXTRA.get((group, option), [])])
    top = group.split("/")[0]
    assert cfg[top] is not None
    torch.set_num_threads(1)
    if top in ("track", "sim", "env", "reward", "vehicle", "randomize"):
        from f1exp.envs.factory import build_env

        if top == "sim" and option == "ros":
            pytest.skip("sim=ros needs a running simulator; tested in tests/ros")
        env = build_env(cfg)
        obs, info = env.reset(seed=0)
        assert env.observation_space.contains(obs)
        env.close()
    elif top == "agent" and option in DRIVERS:
        from f1exp.agents.build import build_policy
        from f1exp.agents.policy import with_pose

        policy = build_policy(cfg, space(cfg))
        action = policy.act(with_pose(policy, space(cfg).sample(), [0.0, 0.0, 0.0]))
        assert action.shape == (2,) and np.all(np.abs(action) <= 1.0)
    elif top == "prefill":
        from f1exp.agents.build import make_policy, policy_context

        context = policy_context(cfg, space(cfg), rng=np.random.default_rng(0))
        action = make_policy(cfg.prefill, context).act(space(cfg).sample())
        assert action.shape == (2,) and np.all(np.abs(action) <= 1.0)
    elif top in ("model", "encoder", "agent"):  # a learner (agent=dreamer's for model, encoder)
        from f1exp.learners.protocol import build_learner

        act = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
        learner = build_learner(cfg, space(cfg), act, torch.device("cpu"))
        assert "parameters" in learner.summary()
        action = learner.policy().act(space(cfg).sample())
        assert action.shape == (2,) and np.all(np.abs(action) <= 1.0)
    elif top == "logger":
        logger = instantiate(cfg.logger)(run_dir=tmp_path, total_steps=10)
        logger.scalar("test/value", 1.0, 0)
        logger.close()
        assert any((tmp_path / cfg.logger.dir).iterdir())
    elif "_target_" in cfg[top]:
        instantiate(cfg[top])


def test_experiments_and_sweeps_are_on_the_search_path():
    cfg = compose(["experiments=smoke"])
    assert cfg.trainer.steps < 5000


def test_invalid_option_names_the_group():
    from hydra.errors import MissingConfigException

    with pytest.raises(MissingConfigException, match="track"):
        compose(["track=nonexistent"])
    # the presets too: a misspelt one is not a run without it
    for group in ("experiments", "sweeps"):
        with pytest.raises(MissingConfigException, match=f"{group}/nonexistent"):
            compose([f"{group}=nonexistent"])


def test_shared_nodes_are_written_once():
    """The walls both backends cast at, the track geometry keys and the car's body come from
    one file each (defaults lists), so they cannot drift apart."""
    mujoco, single = compose(["sim=mujoco"]).sim, compose(["sim=single_track"]).sim
    assert mujoco.walls == single.walls
    geometry = {k for k in compose(["track=oval"]).track if k not in ("_target_",)}
    for option in ("random", "csv"):
        assert geometry - {"straight_length", "radius", "width"} <= set(
            compose([f"track={option}"]).track
        )
    vehicle = instantiate(compose([]).vehicle)
    assert vehicle.body_offset == pytest.approx(vehicle.wheelbase / 2)


def test_compose_hands_out_copies_and_rereads_a_changed_file(tmp_path, monkeypatch):
    """compose() keeps what it composed (it costs about half a second), but every call gets its
    own copy, and a config file changed since composes afresh."""
    from hydra.errors import MissingConfigException

    preset = tmp_path / "experiments" / "probe.yaml"
    preset.parent.mkdir()
    monkeypatch.setenv("F1EXP_ROOT", str(tmp_path))  # the search root: its experiments/ group

    def write(steps: int, mtime_ns: int) -> None:
        preset.write_text(f"# @package _global_\ntrainer:\n  steps: {steps}\n")
        os.utime(preset, ns=(mtime_ns, mtime_ns))  # a distinct time even on a coarse clock

    write(123, 1_000_000_000)
    first = compose(["experiments=probe"])
    assert first.trainer.steps == 123
    first.trainer.steps = 7  # the caller's copy
    assert compose(["experiments=probe"]).trainer.steps == 123
    write(456, 2_000_000_000)
    assert compose(["experiments=probe"]).trainer.steps == 456
    preset.unlink()
    with pytest.raises(MissingConfigException, match="experiments/probe"):
        compose(["experiments=probe"])
