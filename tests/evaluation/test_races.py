"""Races as data: standings from hand-made progress, a scripted race on the oval (one car held,
the other passes it: one overtake), the end at the leader's finish + grace, the tables'
columns, and f1exp-race end to end in a subprocess."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import numpy as np
import pytest

from f1exp.agents.drivers import build_drivers, driver_labels
from f1exp.agents.policy import Policy
from f1exp.config import compose
from f1exp.envs.multi_car import build_parallel_env
from f1exp.evaluation.race_record import Standings
from f1exp.evaluation.race_report import COLUMNS, markdown, race_rows
from f1exp.evaluation.races import RaceSettings, grid_order, race_config, run_race

LENGTH = 100.0  # m, of the hand-made track


def info(progress, lap=0, contacts=()):
    return {"total_progress": progress, "lap": lap, "lap_times": [], "pose": [0.0, 0.0, 0.0],
            "speed": 0.0, "contacts": list(contacts)}  # fmt: skip


def test_a_pass_counts_once_for_the_car_that_gained_and_jitter_not_at_all():
    s = Standings(2, LENGTH, laps=1, margin=0.5)
    s.start([info(0.0), info(-0.02)])  # car 0 on pole, car 1 two metres behind
    assert s.positions() == [1, 2]
    # side by side: car 1 draws level and leads by less than the margin, back and forth
    for t, p in enumerate([-0.001, 0.004, -0.002, 0.004]):
        s.step(0.1 * t, {0: info(0.0), 1: info(p)}, {})
    assert s.overtakes == []
    s.step(1.0, {0: info(0.0), 1: info(0.006)}, {})  # 0.6 m ahead: past
    s.step(1.1, {0: info(0.0), 1: info(0.02)}, {})
    assert [(o.by, o.on) for o in s.overtakes] == [(1, 0)]
    assert s.positions() == [2, 1]
    s.step(1.2, {0: info(0.03), 1: info(0.02)}, {})  # and car 0 back past by a metre
    assert [(o.by, o.on) for o in s.overtakes] == [(1, 0), (0, 1)]


def test_passing_a_car_that_is_out_is_no_overtake_and_contacts_count_once():
    s = Standings(2, LENGTH, laps=1, margin=0.5)
    s.start([info(0.0), info(-0.02)])
    hit = [{"cause": "car", "other": 1, "at_fault": False}]
    s.step(0.1, {0: info(0.0, contacts=hit), 1: info(-0.01)}, {0: "car_contact"})  # car 0 out
    s.step(0.2, {1: info(0.05)}, {})
    assert s.overtakes == [] and s.out == ["car_contact", None] and s.out_time == [0.1, None]
    assert s.contacts[0] == {"wall": 0, "car": 1, "car_at_fault": 0}
    assert s.collisions == [(0.1, 0, 1)]  # once for the race, though car 1 saw no contact
    results = s.results(["a", "b"], [1, 2], "time_limit")
    assert [(r.position, r.result) for r in results] == [(2, "car_contact"), (1, "time_limit")]
    assert [r.out_time for r in results] == [0.1, None]  # car 1 ran to the race's end


class Fixed(Policy):
    """Drives at a fixed (steering, speed) command."""

    def __init__(self, actions, speed: float) -> None:
        self.action = actions.to_action(0.0, speed)

    def act(self, obs):
        return self.action


def oval_config(*overrides):
    return compose(["track=oval", "sim=single_track", *overrides])


def test_a_scripted_race_one_car_held_the_other_passes_it():
    # On the oval's bottom straight: car 0 on pole held at 0 m/s, car 1 from 2 m behind at
    # 3 m/s straight ahead in its own lane (a metre to the right of car 0's), for 3 s.
    cfg = race_config(
        oval_config("env.action.v_min=0.0", "race.grid.stagger=0.5", "race.time_limit=3.0"), 2
    )
    env = build_parallel_env(cfg)
    actions = env.seats[0].actions
    settings = RaceSettings.from_config(cfg.race)
    try:
        race = run_race(env, [Fixed(actions, 0.0), Fixed(actions, 3.0)], ["held", "passer"],
                        settings, seed=0)  # fmt: skip
    finally:
        env.close()
    held, passer = race.cars
    assert race.ended_by == "time_limit" and race.time == pytest.approx(3.0)
    assert [(o.by, o.on) for o in race.overtakes] == [(1, 0)]
    assert (passer.overtakes, held.overtaken, passer.position, held.position) == (1, 1, 1, 2)
    assert held.progress == pytest.approx(-0.5 / env.track.length, abs=1e-3)  # 0.5 m behind
    assert passer.result == held.result == "time_limit"
    assert passer.car_contacts == held.car_contacts == 0
    assert np.ptp(held.trajectory[:, 0]) < 1e-6 and np.ptp(passer.trajectory[:, 0]) > 7.0


def test_the_race_ends_at_the_leaders_finish_plus_grace():
    cfg = race_config(oval_config("race.laps=1", "race.grace=2.0"), 2)
    nodes = [{"agent": "ftg"}, {"agent": "ftg", "speed_scale": 0.5}]
    env = build_parallel_env(cfg)
    try:
        drivers = build_drivers(cfg, nodes, "race.drivers", env.observation_space("car_0"))
        labels = driver_labels(nodes, "race.drivers")
        race = run_race(env, drivers, labels, RaceSettings.from_config(cfg.race), seed=0)
        dt = env.fleet.control_dt
    finally:
        env.close()
    leader, slow = race.by_position()
    assert labels == ["ftg", "ftg x0.5"] and leader.driver == "ftg"
    assert race.ended_by == "grace" and leader.result == "finished" and leader.gap == 0.0
    assert leader.race_time + 2.0 <= race.time < leader.race_time + 2.0 + dt + 1e-9
    assert (slow.result, slow.race_time, slow.gap, slow.laps) == ("grace", None, None, 0)


def test_grid_orders():
    assert grid_order("listed", 3, 2, 0) == [0, 1, 2]
    assert [grid_order("rotate", 2, j, 0) for j in range(3)] == [[0, 1], [1, 0], [0, 1]]
    assert sorted(grid_order("drawn", 4, 0, 7)) == [0, 1, 2, 3]
    assert grid_order("drawn", 4, 0, 7) == grid_order("drawn", 4, 5, 7)  # the seed's alone


def test_the_tables_columns(tmp_path):
    s = Standings(2, LENGTH, laps=1, margin=0.5)
    s.start([info(0.0), info(-0.02)])
    from f1exp.evaluation.races import RaceResult

    race = RaceResult("oval", 0, 1, "time_limit", 1.0, s.results(["a", "b"], [1, 2], "time_limit"))
    rows = race_rows([race])
    assert COLUMNS == ("circuit", "seed", "position", "driver", "grid", "result", "laps",
                       "race_time", "out_time", "gap", "overtakes", "overtaken", "wall_contacts",
                       "car_contacts", "car_contacts_at_fault")  # fmt: skip
    assert [tuple(r) for r in rows] == [COLUMNS, COLUMNS]
    text = markdown([race], ["a", "b"], "t")
    assert "| " + " | ".join(COLUMNS) + " |" in text and "ahead of b" in text


@pytest.mark.integration
def test_f1exp_race_end_to_end_on_the_oval(tmp_path):
    run = tmp_path / "run"
    cmd = [sys.executable, "-m", "f1exp.race", "track=oval", "~track.name", "race.laps=1",
           "race.circuits=null", "race.seeds=2", f"hydra.run.dir={run}"]  # fmt: skip
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    table = list(csv.DictReader(open(run / "races.csv")))
    assert tuple(table[0]) == COLUMNS and len(table) == 4
    assert [r["seed"] for r in table] == ["0", "0", "1", "1"]
    # grid.order=rotate (the preset): each driver on pole once
    poles = {r["driver"] for r in table if r["grid"] == "1"}
    assert poles == {"ftg", "pure_pursuit x0.85"}
    results = json.loads((run / "results.json").read_text())
    assert results["provenance"]["agent"] == ["ftg", "pure_pursuit x0.85"]
    assert len(results["races"]) == 2 and set(results["totals"]["ahead"]) == poles
    assert (run / "races" / "oval_0.png").stat().st_size > 0
    assert "## Totals over 2 races" in (run / "races.md").read_text()


def test_a_race_video_draws_every_car_in_its_colour(tmp_path):
    from f1exp.evaluation.race_video import race_video
    from f1exp.sim.render import car_color

    cfg = race_config(oval_config("race.time_limit=1.0", "eval.video=true", "eval.video_fps=5",
                                  "eval.video_width=320", "eval.video_height=240"), 2)  # fmt: skip
    env = build_parallel_env(cfg)
    actions = env.seats[0].actions
    try:
        video = race_video(cfg.eval, tmp_path, "race", ["a", "b"], [1, 0], 1, env.fleet.control_dt)
        run_race(env, [Fixed(actions, 1.0), Fixed(actions, 1.0)], ["a", "b"],
                 RaceSettings.from_config(cfg.race), seed=0, on_frame=video)  # fmt: skip
        paths = video.finish()
    finally:
        env.close()
    import imageio.v3 as iio

    assert [p.name for p in paths] == ["race.mp4", "race.gif"]
    frames = iio.imread(paths[0], index=None)
    assert frames.shape == (6, 240, 320, 3)  # reset + 25 steps at a frame every 5th
    first = iio.imread(paths[0], index=0).reshape(-1, 3).astype(int)
    for k in (0, 1):  # car 0 drawn in driver 1's colour, car 1 in driver 0's
        near = np.abs(first - np.array(car_color(k))).max(axis=1) < 40
        assert near.sum() > 20
