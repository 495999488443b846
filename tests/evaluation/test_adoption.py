"""A checkpoint drives under its own observation contract: its keys adopted and logged, an
explicit command-line override against it refused with the overrides that fit, the contract
read from the checkpoint's entry or, for an older file, from its saved config."""

from __future__ import annotations

import logging

import pytest
from omegaconf import OmegaConf

from f1exp.checkpoint import save_checkpoint
from f1exp.config import compose
from f1exp.evaluation.adoption import adopt_checkpoint_contract, adopt_contract, override_key
from f1exp.sensors.observation import ObservationContract
from f1exp.sensors.saved_contract import saved_contract


def generalist_env():
    """The env contract of experiments=generalist: the 8 m/s envelope and speed scale."""
    return ObservationContract.from_env(compose(["experiments=generalist"]).env)


def test_a_checkpoints_contract_is_adopted_key_by_key_and_logged(caplog):
    cfg = compose(["agent=dreamer", "checkpoint=agent.pt", "track=oval"])
    with caplog.at_level(logging.INFO, logger="f1exp.evaluation.adoption"):
        out = adopt_contract(cfg, generalist_env(), [], "agent.pt")
    assert out.env.action.v_max == 8.0 and out.env.speed_scale == 8.0
    assert ObservationContract.from_env(out.env) == generalist_env()
    assert cfg.env.action.v_max == 5.0  # the caller's config is left as it was
    assert out.track == cfg.track and out.sim == cfg.sim  # the circuit and simulator are kept
    assert out.env.lidar.noise_std == cfg.env.lidar.noise_std  # noise is no part of it
    lines = [r.getMessage() for r in caplog.records]
    assert lines == [
        "env.speed_scale: 5.0 -> 8.0 (from the checkpoint)",
        "env.action.v_max: 5.0 -> 8.0 (from the checkpoint)",
    ]


def test_nothing_to_adopt_returns_the_config_itself():
    cfg = compose(["experiments=generalist", "agent=dreamer", "checkpoint=agent.pt"])
    assert adopt_contract(cfg, generalist_env(), ["env.action.v_max=8.0"], "agent.pt") is cfg


@pytest.mark.parametrize(
    "override",
    ["env.action.v_max=5.0", "env.action={v_min: 0.5, v_max: 5.0}", "+env.action.v_max=5"],
)
def test_an_explicit_override_against_the_checkpoint_is_refused_with_what_fits(override):
    cfg = compose(["agent=dreamer", "checkpoint=agent.pt"])
    with pytest.raises(ValueError) as e:
        adopt_contract(cfg, generalist_env(), [override, "track=oval"], "agent.pt")
    message = str(e.value)
    assert "env.action.v_max=5.0" in message and "agent.pt" in message
    assert "the overrides that fit it: env.action.v_max=8.0" in message
    assert "speed_scale" not in message  # not set on the command line: adopted, not refused


def test_override_keys():
    assert override_key("env.action.v_max=6") == "env.action.v_max"
    assert override_key("++env.speed_scale=8") == "env.speed_scale"
    assert override_key("env=fast") == "env"
    assert override_key("experiments=generalist") == "experiments"


def test_the_contract_comes_from_the_entry_or_an_old_checkpoints_config(tmp_path):
    env = OmegaConf.to_container(compose(["experiments=generalist"]).env, resolve=True)
    old = tmp_path / "old.pt"
    save_checkpoint(old, {"config": {"env": env}, "agent": {}, "counters": {}})
    assert saved_contract(old) == generalist_env()
    new = tmp_path / "new.pt"
    entry = ObservationContract.from_env(compose(["env.lidar.downsample=20"]).env)
    payload = {"config": {"env": env}, "contract": entry.to_dict(), "agent": {}, "counters": {}}
    save_checkpoint(new, payload)
    assert saved_contract(new) == entry  # the entry, not the config, is the contract


def test_adopt_checkpoint_contract_reads_the_file_and_skips_hand_written_drivers(tmp_path):
    env = OmegaConf.to_container(compose(["experiments=generalist"]).env, resolve=True)
    path = tmp_path / "agent.pt"
    save_checkpoint(path, {"config": {"env": env}, "agent": {}, "counters": {}})
    cfg = compose(["agent=dreamer", f"checkpoint={path}"])
    assert adopt_checkpoint_contract(cfg, overrides=[]).env.action.v_max == 8.0
    ftg = compose(["agent=ftg", f"checkpoint={path}"])
    assert adopt_checkpoint_contract(ftg, overrides=[]) is ftg


def test_the_trainers_checkpoints_carry_the_contract(tmp_path):
    from f1exp.checkpoint import export_weights, load_checkpoint
    from f1exp.training.checkpoint import Counters, save_best, save_run

    class Learner:  # only its state is saved
        def state_dict(self, with_optimizer=True):
            return {}

        def run_state(self):
            return {}

    cfg = compose(["experiments=generalist"])
    save_best(tmp_path / "best.pt", cfg, Learner(), Counters(), {})
    save_run(tmp_path / "checkpoint.pt", cfg, Learner(), Counters())
    export_weights(tmp_path / "checkpoint.pt", tmp_path / "agent.pt")  # what ships keeps it
    for name in ("best.pt", "checkpoint.pt", "agent.pt"):
        payload = load_checkpoint(tmp_path / name)
        assert payload["contract"] == generalist_env().to_dict()
