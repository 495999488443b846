"""A run saved by an older version resumes: settings added since then take today's defaults."""

from omegaconf import OmegaConf

from f1exp.config import compose
from f1exp.training.trainer import fill_new_settings


def test_settings_the_run_predates_are_filled_and_named():
    current = compose(["experiments=smoke"])
    saved = OmegaConf.create(OmegaConf.to_container(current, resolve=True))
    del saved.trainer["stop_signals"]  # added after the run began
    del saved.env.wrong_way["terminate"]
    del saved["checkpoint"]
    saved.trainer.train_ratio = 7  # the run's own value, kept

    added = fill_new_settings(saved, current)

    assert sorted(added) == ["checkpoint", "env.wrong_way.terminate", "trainer.stop_signals"]
    assert list(saved.trainer.stop_signals) == list(current.trainer.stop_signals)
    assert saved.env.wrong_way.terminate is current.env.wrong_way.terminate
    assert saved.checkpoint is None and saved.trainer.train_ratio == 7


def test_a_config_with_every_setting_is_left_alone():
    current = compose(["experiments=smoke"])
    saved = OmegaConf.create(OmegaConf.to_container(current, resolve=True))
    before = OmegaConf.to_container(saved)
    assert fill_new_settings(saved, current) == []
    assert OmegaConf.to_container(saved) == before
