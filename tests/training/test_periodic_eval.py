"""trainer.eval.tracks names: NAME@SEED picks a seeded track option (held-out generator seeds)."""

import pytest

from f1exp.config import compose
from f1exp.training.periodic_eval import track_config


def test_a_seeded_option_is_that_option_with_the_seed():
    cfg = compose(["experiments=generalist"])
    node = track_config("generator@2147483648", cfg)
    assert node._target_ == cfg.track._target_ and node.seed == 2**31
    assert track_config("train", cfg).seed == cfg.track.seed
    assert track_config("oval", cfg)._target_.endswith("oval")


@pytest.mark.parametrize(
    ("name", "message"),
    [("generator@abc", "the seed after '@' must be an integer"), ("ovl", "not a track option")],
)
def test_bad_names_say_what_is_wrong(name, message):
    with pytest.raises(ValueError, match=message):
        track_config(name, compose([]))
