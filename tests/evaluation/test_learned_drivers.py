"""A learned driver (DreamerV3 from a checkpoint) in races and as an opponent: its car drives
under the checkpoint's observation contract, the other cars under theirs."""

from __future__ import annotations

from pathlib import Path

import pytest
from omegaconf import OmegaConf

from f1exp.agents.drivers import build_drivers, driver_envs
from f1exp.config import REPO_ROOT, compose
from f1exp.evaluation.races import race_config

AGENT = Path(REPO_ROOT) / "experiments" / "results" / "generalist" / "agent.pt"
needs_agent = pytest.mark.skipif(not AGENT.is_file(), reason="no shipped generalist checkout")
DREAMER = {"agent": "dreamer", "checkpoint": str(AGENT), "name": "generalist"}


@needs_agent
def test_a_checkpoint_driver_adopts_its_contract_in_its_own_car_only():
    cfg = race_config(compose(["track=oval", "sim=single_track"]), 2)
    envs = driver_envs(cfg, [DREAMER, {"agent": "ftg"}], "race.drivers")
    assert (envs[0].speed_scale, envs[0].action.v_max) == (8.0, 8.0)  # the generalist's
    assert envs[1] is cfg.env and cfg.env.action.v_max == 5.0  # the race's, untouched
    assert envs[0].time_limit == cfg.env.time_limit  # the race's rules stay


@needs_agent
def test_a_checkpoint_trained_on_another_lidar_is_refused():
    cfg = race_config(compose(["track=oval", "sim=single_track", "env.lidar.beams=540"]), 2)
    with pytest.raises(ValueError, match=r"race.drivers\[0\].*trained with env.lidar.beams=1080"):
        build_drivers(cfg, [DREAMER, {"agent": "ftg"}], "race.drivers")


@needs_agent
def test_the_generalist_races_ftg_on_a_real_circuit(real_tracks, tmp_path):
    """f1exp-race's races(): the generalist on pole against FTG on Spielberg for 8 s (200
    steps at 25 Hz): it drives its 8 m/s envelope, forward, and the tables list it."""
    from f1exp.race import races

    cfg = compose(["experiments=race", f"track.folder={real_tracks}", "race.seeds=1",
                   "race.circuits=[Spielberg]", "race.time_limit=8.0", "race.grid.order=listed",
                   f"race.out={tmp_path}"])  # fmt: skip
    cfg.race.drivers = OmegaConf.create([DREAMER, {"agent": "ftg"}])
    summary = races(cfg, tmp_path)
    assert set(summary["drivers"]) == {"generalist", "ftg"}
    (race,) = OmegaConf.create((tmp_path / "results.json").read_text()).races
    generalist = next(c for c in race.cars if c.driver == "generalist")
    assert race.time == pytest.approx(8.0) and race.circuit == "Spielberg"
    assert generalist.progress > 0.05  # laps: over 5 % of the lap in 8 s from a standing start
    assert "generalist" in (tmp_path / "races.md").read_text()
