"""f1exp-eval in a real subprocess: results.json in the documented format, a trajectory PNG."""

import json
import subprocess
import sys

import pytest


@pytest.mark.integration
def test_ftg_evaluation_writes_results(tmp_path):
    run_dir = tmp_path / "eval"
    cmd = [
        sys.executable,
        "-m",
        "f1exp.evaluate",
        "agent=ftg",
        "track=oval",
        "sim=single_track",
        "eval.episodes=2",
        "eval.laps=1",
        f"hydra.run.dir={run_dir}",
    ]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    results = json.loads((run_dir / "results.json").read_text())
    assert len(results["episodes"]) == 2
    for ep in results["episodes"]:
        assert set(ep) >= {"laps", "lap_times", "collision", "progress", "steps"}
        assert ep["laps"] == 1 and not ep["collision"]
        assert len(ep["lap_times"]) == 1 and 10.0 < ep["lap_times"][0] < 60.0
        assert ep["progress"] >= 1.0
    assert results["summary"]["collision_rate"] == 0.0
    assert (run_dir / "trajectory_0.png").stat().st_size > 1000
    assert (run_dir / ".hydra" / "config.yaml").exists()


@pytest.mark.integration
def test_bad_config_value_is_reported_with_its_key(tmp_path):
    cmd = [
        sys.executable,
        "-m",
        "f1exp.evaluate",
        "agent=ftg",
        "track=oval",
        "env.action.v_min=9",
        f"hydra.run.dir={tmp_path}",
    ]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert done.returncode != 0
    assert "env.action.v_min" in done.stderr


def test_episodes_in_worker_processes_match_the_sequential_ones(tmp_path):
    """eval.num_envs=2 with worker processes: episode k < 2 starts with seed + k, as in the
    sequential run, so (deterministic FTG, single_track) the episodes are the same."""
    from f1exp.config import compose
    from f1exp.evaluate import evaluate

    common = ["agent=ftg", "track=oval", "sim=single_track", "eval.episodes=2", "eval.laps=1"]
    common += ["eval.time_limit=3.0", "eval.render_png=false"]
    runs = {}
    for n, workers in ((1, "none"), (2, "process")):
        out = tmp_path / f"{n}"
        out.mkdir()
        cfg = compose([*common, f"eval.num_envs={n}", f"eval.workers={workers}"])
        runs[n] = evaluate(cfg, out)["episodes"]
    assert len(runs[2]) == 2
    assert runs[2] == runs[1]
    assert all(ep["steps"] == 75 and not ep["collision"] for ep in runs[1])  # 3 s at 25 Hz


def test_evaluation_returns_its_objective_to_hydra(tmp_path):
    from f1exp.config import compose
    from f1exp.evaluate import _evaluate

    common = ["agent=ftg", "track=oval", "sim=single_track", "eval.episodes=1", "eval.laps=1"]
    cfg = compose([*common, "eval.render_png=false", "eval.objective=lap_time"])
    outcome = _evaluate(cfg, tmp_path)
    summary = json.loads((tmp_path / "results.json").read_text())["summary"]
    assert outcome.objective == summary["mean_lap_time"] and 10.0 < outcome.objective < 60.0
    assert outcome.details["objective_name"] == "lap_time"
