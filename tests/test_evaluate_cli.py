"""f1exp-eval in a real subprocess: results.json in the documented format, a trajectory PNG."""

import json
import subprocess
import sys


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
