"""The evaluation time limit: from the track with eval.time_limit=auto (so the presets' commands
finish the laps they ask for), and an episode it cuts short is a warning and counted."""

import logging

import pytest

from f1exp.config import compose
from f1exp.envs.factory import build_env
from f1exp.evaluation.harness import evaluation_config
from f1exp.evaluation.record import EpisodeResult, cut_short, summarize, warn_cut_short

MONZA_LAP = 78.5  # s, the shipped generalist's Monza lap (experiments/results/generalist)


def result(laps, reason, time_limit=100.0):
    return EpisodeResult(laps, [50.0] * laps, reason == "collision", laps, 10, end_reason=reason,
                         time_limit=time_limit, time=time_limit)  # fmt: skip


def test_episodes_the_clock_cut_short_are_counted_and_warned(caplog):
    episodes = [result(2, "laps"), result(1, "time_limit", 150.0), result(0, "collision")]
    summary = summarize(episodes)
    assert summary["time_limited"] == 1 and summary["time_limit"] == 150.0
    assert cut_short(episodes, 2) == [1]
    with caplog.at_level(logging.WARNING):
        warn_cut_short(episodes, 2, "eval")
    assert "eval episode 1: the time limit (150.0 s) ended it after 1 of 2 laps" in caplog.text


def test_auto_follows_the_track_length(real_tracks):
    cfg = compose(["agent=ftg", "track=circuit", "track.name=Spa", "eval.laps=2"])
    cfg = evaluation_config(cfg)
    assert cfg.env.time_limit == "auto" and cfg.env.min_mean_speed == cfg.eval.min_mean_speed
    env = build_env(cfg)
    assert env.time_limit == pytest.approx(2 * env.track.length / cfg.eval.min_mean_speed)
    env.close()


@pytest.mark.parametrize("preset", ["generalist", "specialist"])
def test_the_presets_fit_two_monza_laps_of_the_generalist(preset, real_tracks):
    """The README evaluates the generalist on Monza with experiments=generalist: 2 laps of
    78.5 s must fit (a fixed 150 s cut them)."""
    overrides = [f"experiments={preset}", "agent=ftg", "track=circuit", "track.name=Monza"]
    cfg = evaluation_config(compose([*overrides, "randomize=none", "eval.laps=2"]))
    env = build_env(cfg)
    assert env.time_limit > 1.25 * 2 * MONZA_LAP
    env.close()
