"""Every conf/track/*.yaml instantiates through Hydra, and names every number its factory takes."""

from __future__ import annotations

import inspect
from pathlib import Path

import pytest
from hydra.utils import get_method, instantiate
from omegaconf import OmegaConf

from f1exp.config import group_option
from f1exp.tracks import Track

CONF_TRACK = Path(__file__).resolve().parents[2] / "conf" / "track"
OPTIONS = sorted(p.stem for p in CONF_TRACK.glob("*.yaml"))
# What an option needs given before it resolves (its path derives from the circuit's name).
NEEDS = {"circuit": ["track.name=Spielberg"]}


def test_the_four_options_exist():
    assert OPTIONS == ["circuit", "csv", "generator", "oval", "random"]


@pytest.mark.parametrize("option", OPTIONS)
def test_yaml_keys_are_the_factory_parameters(option):
    cfg = group_option("track", option, *NEEDS.get(option, []))
    factory = get_method(cfg._target_)
    params = dict(inspect.signature(factory).parameters)
    if option == "circuit":  # load_circuit passes the loader's settings on to load_csv
        from f1exp.tracks import load_csv

        params.pop("loader")
        params.update(inspect.signature(load_csv).parameters)
    keys = set(cfg) - {"_target_"}
    assert keys == set(params), f"{option}.yaml keys differ from {cfg._target_}'s parameters"


@pytest.mark.parametrize("option", OPTIONS)
def test_instantiates_with_hydra(option, request):
    cfg = group_option("track", option, *NEEDS.get(option, []))
    if option == "csv":
        circuits = request.getfixturevalue("circuits_dir")
        cfg.path = str(circuits / "Spielberg_centerline.csv")
    if option == "circuit":
        cfg.folder = str(request.getfixturevalue("circuits_dir"))
        cfg.path = str(Path(cfg.folder) / "Spielberg_centerline.csv")
    track = instantiate(cfg)
    assert isinstance(track, Track)
    assert track.length > 0 and len(track.left_wall) > 3 and len(track.right_wall) > 3


def test_csv_and_random_keys():
    csv = group_option("track", "csv")
    assert OmegaConf.is_missing(csv, "path") and csv.scale == 1.0
    random = group_option("track", "random")
    assert isinstance(random.seed, int)
    # The default training track: about 60-100 m of 2.2 m wide road.
    assert 60 <= random.length <= 100 and random.width == 2.2
