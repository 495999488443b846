import numpy as np
import pytest

from f1exp.evaluation.record import better, episode_record, objective, summarize


def infos(laps, lap_times, progress, collision, steps=3):
    rows = [
        {"pose": np.array([i, 0.0, 0.0]), "speed": float(i), "lap": 0, "lap_times": [],
         "collision": False, "total_progress": 0.0, "wrong_way": False, "time": 0.04 * i,
         "domain": {}}
        for i in range(steps)
    ]  # fmt: skip
    rows[-1].update(lap=laps, lap_times=lap_times, total_progress=progress, collision=collision)
    return rows


def test_the_record_of_an_episode_from_its_infos():
    rec = episode_record(infos(1, [20.5], 1.2, False, steps=4), reward=3.5)
    assert rec.steps == 3 and rec.laps == 1 and rec.lap_times == [20.5] and rec.reward == 3.5
    np.testing.assert_array_equal(rec.trajectory[:, 0], [0, 1, 2, 3])
    np.testing.assert_array_equal(rec.speeds, [0, 1, 2, 3])
    with pytest.raises(ValueError):
        episode_record([])


def test_summaries_objectives_and_the_better_evaluation():
    lapped = summarize([episode_record(infos(1, [20.0], 1.0, False)),
                        episode_record(infos(1, [22.0], 1.0, False))])  # fmt: skip
    crashed = summarize([episode_record(infos(0, [], 0.3, True))])
    assert lapped["mean_lap_time"] == 21.0 and lapped["total_laps"] == 2
    assert objective(lapped, "progress", 600.0) == 1.0
    assert objective(lapped, "lap_time", 600.0) == 21.0
    assert objective(crashed, "lap_time", 600.0) == 600.0  # no lap: the time limit
    with pytest.raises(ValueError, match="objective"):
        objective(lapped, "speed", 600.0)
    assert better(lapped, None) and better(lapped, crashed) and not better(crashed, lapped)
    faster = {**lapped, "mean_lap_time": 19.0}
    assert better(faster, lapped) and not better(lapped, faster)
    overshot = {**lapped, "mean_progress": 1.0004}  # slower, but a step further past the line
    assert better(faster, overshot) and not better(overshot, faster)
    further = {**crashed, "mean_progress": 0.5}  # no lap either way: progress decides
    assert better(further, crashed) and not better(crashed, further)
