"""The leaderboard: its totals and files from hand-made rows, and f1exp-leaderboard end to end
in a real subprocess on two circuits (synthetic ones in a folder of their own, F1EXP_TRACKS),
two worker processes."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from f1exp.evaluation.leaderboard import CircuitRow, totals
from f1exp.evaluation.leaderboard_report import markdown, write_csv
from f1exp.evaluation.record import EpisodeResult


def episode(laps, times, collision=False, progress=None):
    return EpisodeResult(
        laps=laps,
        lap_times=times,
        collision=collision,
        progress=laps if progress is None else progress,
        steps=10,
        trajectory=np.zeros((11, 2)),
        speeds=np.zeros(11),
    )


def rows():
    return [
        CircuitRow("A", 300.0, 40.0, 2, [episode(2, [50.0, 48.0])]),
        CircuitRow("B", 200.0, 20.0, 2, [episode(1, [30.0], collision=True, progress=1.5)]),
        CircuitRow("C", 250.0, None, 2, [episode(2, [31.0, 30.0])]),
        CircuitRow("D", 100.0, 10.0, 2, [episode(0, [], collision=True, progress=0.25)]),
    ]


def test_rows_and_totals_by_hand(tmp_path):
    a, b, c, d = rows()
    assert (a.lap_time, a.ratio, a.clean) == (48.0, 1.2, True)
    assert (b.clean_laps, b.ratio, b.clean, b.collisions) == (1, 1.5, False, 1)
    assert c.ratio is None and c.clean and d.lap_time is None and d.ratio is None
    t = totals(rows())
    assert t["clean_circuits"] == 2 and t["clean_laps"] == 5 and t["laps_wanted"] == 8
    assert t["median_ratio"] == pytest.approx(1.35)  # of 1.2 and 1.5
    assert t["collisions"] == 2 and t["mean_progress"] == pytest.approx((2 + 1.5 + 2 + 0.25) / 4)
    table = markdown(rows(), "test")
    assert "| A | 300 | 40.0 | 1/1 | 2/2 | 48.00 | 1.200 | 0 | 2.000 |" in table
    assert "| D | 100 | 10.0 | 0/1 | 0/2 | - | - | 1 | 0.250 |" in table
    assert "**2/4** (2/4 circuits clean on every seed, 2/4 on at least one)" in table
    assert "**5/8**" in table and "**median 1.350** (of 2)" in table
    write_csv(rows(), tmp_path / "t.csv")
    read = list(csv.DictReader(open(tmp_path / "t.csv")))
    assert [r["circuit"] for r in read] == ["A", "B", "C", "D"]
    assert read[0]["ratio"] == "1.2" and read[2]["ratio"] == "" and read[3]["lap_time_s"] == ""


def test_reliability_over_seeds_by_hand(tmp_path):
    """Three seeds of one episode of 2 laps: the share of clean runs, the median and range of
    the runs' fastest laps, and the totals on every seed and on at least one."""
    flaky = CircuitRow(
        "F",
        300.0,
        40.0,
        6,
        [episode(2, [50.0, 46.0]), episode(1, [51.0], collision=True, progress=1.5),
         episode(2, [49.0, 48.0])],
        seeds=3,
    )  # fmt: skip
    steady = CircuitRow("S", 200.0, 20.0, 6, [episode(2, [25.0, 24.0])] * 3, seeds=3)
    assert [len(run) for run in flaky.runs] == [1, 1, 1]
    assert (flaky.clean_runs, flaky.clean, flaky.run_lap_times) == (2, False, [46.0, 51.0, 48.0])
    assert flaky.lap_time == 48.0 and flaky.lap_time_range == (46.0, 51.0)
    assert flaky.ratio == pytest.approx(1.2)
    assert steady.clean and steady.clean_share == 1.0 and steady.lap_time_range == (24.0, 24.0)
    t = totals([flaky, steady])
    assert (t["clean_circuits"], t["clean_any"], t["clean_runs"], t["runs"]) == (1, 2, 5, 6)
    table = markdown([flaky, steady], "seeds")
    assert "| F | 300 | 40.0 | 2/3 | 5/6 | 48.00 (46.00-51.00) | 1.200 | 1 | 1.833 |" in table
    assert "| S | 200 | 20.0 | 3/3 | 6/6 | 24.00 | 1.200 | 0 | 2.000 |" in table
    assert "(1/2 circuits clean on every seed, 2/2 on at least one)" in table
    write_csv([flaky, steady], tmp_path / "s.csv")
    read = list(csv.DictReader(open(tmp_path / "s.csv")))
    assert (read[0]["clean_runs"], read[0]["runs"], read[0]["clean_share"]) == ("2", "3", "0.667")
    assert (read[0]["lap_time_min_s"], read[0]["lap_time_max_s"]) == ("46.0", "51.0")
    with pytest.raises(ValueError, match="episodes in 2 runs"):
        CircuitRow("X", 1.0, None, 2, [episode(1, [1.0])] * 3, seeds=2)


def ring(folder, name, radius, speed, points=150):
    """A circle centerline of 1.1 m half-widths and a raceline 0.3 m inside it at one speed."""
    u = np.linspace(0, 2 * np.pi, points, endpoint=False)
    center = [f"{radius * np.cos(a):.6f}, {radius * np.sin(a):.6f}, 1.1, 1.1" for a in u]
    (folder / f"{name}_centerline.csv").write_text(
        "# x_m, y_m, w_tr_right_m, w_tr_left_m\n" + "\n".join(center)
    )
    r = radius - 0.3
    line = [f"0; {r * np.cos(a):.6f}; {r * np.sin(a):.6f}; 0; 0; {speed}; 0" for a in u]
    header = "# id\n# id\n# s_m; x_m; y_m; psi_rad; kappa_radpm; vx_mps; ax_mps2\n"
    (folder / f"{name}_raceline.csv").write_text(header + "\n".join(line))
    return 2 * np.pi * r / speed  # its lap time, near enough (150 chords)


@pytest.mark.integration
def test_leaderboard_end_to_end(tmp_path):
    folder = tmp_path / "circuits"
    folder.mkdir()
    ideal = {"Small": ring(folder, "Small", 8.0, 4.0), "Large": ring(folder, "Large", 12.0, 5.0)}
    run = tmp_path / "run"
    cmd = [
        sys.executable,
        "-m",
        "f1exp.leaderboard",
        "agent=pure_pursuit",
        "sim=single_track",
        "leaderboard.circuits=[Small,Large]",
        "leaderboard.workers=2",
        "eval.laps=1",
        "leaderboard.seeds=2",
        f"hydra.run.dir={run}",
    ]
    env = {**os.environ, "F1EXP_TRACKS": str(folder)}
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=env)
    assert done.returncode == 0, done.stderr[-3000:]
    table = list(csv.DictReader(open(run / "leaderboard.csv")))
    assert [r["circuit"] for r in table] == ["Small", "Large"]
    for r in table:
        assert r["clean_laps"] == "2" and r["collisions"] == "0"
        assert (r["clean_runs"], r["runs"], r["end_reasons"]) == ("2", "2", "laps:2")
        assert float(r["raceline_s"]) == pytest.approx(ideal[r["circuit"]], rel=1e-3)
        # Pure pursuit at 0.9 x the raceline's speed, from a standing start off the line.
        assert 1 / 0.9 - 0.01 < float(r["ratio"]) < 1.3
    md = (run / "leaderboard.md").read_text()
    assert "pure_pursuit on sim=single_track" in md
    assert "(2/2 circuits clean on every seed, 2/2 on at least one)" in md
    assert (run / "trajectories.png").stat().st_size > 5000
    results = json.loads((run / "results.json").read_text())
    assert results["summary"]["clean_circuits"] == 2
    assert results["provenance"]["agent"] == "pure_pursuit"
    assert len(results["circuits"][0]["episodes"]) == 2
    assert results["circuits"][0]["seeds"] == [0, 1]


@pytest.mark.integration
def test_unknown_circuit_is_one_line_naming_the_circuits(tmp_path):
    folder = tmp_path / "circuits"
    folder.mkdir()
    ring(folder, "Small", 8.0, 4.0)
    cmd = [sys.executable, "-m", "f1exp.leaderboard", "agent=ftg", "leaderboard.circuits=[Smal]"]
    cmd.append(f"hydra.run.dir={tmp_path / 'run'}")
    env = {**os.environ, "F1EXP_TRACKS": str(folder)}
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=env)
    assert done.returncode == 2
    assert "no circuit named 'Smal'" in done.stderr and "Small" in done.stderr


def test_the_preset_gives_circuits_and_the_raceline_envelope():
    from f1exp.config import compose

    cfg = compose(["experiments=leaderboard"])
    assert cfg.track._target_ == "f1exp.tracks.load_circuit"
    assert cfg.env.action.v_max == 8.0 and cfg.leaderboard.circuits == "all"
    assert cfg.eval.laps == 2 and cfg.eval.episodes == 1
