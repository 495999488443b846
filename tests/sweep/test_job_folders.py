"""A sweep job's folder name (conf/hydra/default.yaml hydra.sweep.subdir) carries its overrides
without commas, which shells, CSV and Hydra's own sweep syntax read as separators."""

from hydra import compose, initialize_config_dir

from f1exp.config import CONF_DIR, set_search_root


def test_job_folder_names_join_overrides_without_commas():
    set_search_root()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base=None):
        cfg = compose("config", ["encoder=mlp", "seed=1"], return_hydra_config=True)
    name = cfg.hydra.job.override_dirname
    assert name == "encoder=mlp__seed=1" and "," not in name
