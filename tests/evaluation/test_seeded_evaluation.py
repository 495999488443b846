"""Evaluation repeats exactly: episode k runs with seed + k (env reset, LiDAR noise, randomised
domain and track, the policy's own draws), in one env and in a vector env alike, and the same
command twice writes the same results.json, on both local simulators."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from f1exp.config import REPO_ROOT, compose
from f1exp.evaluation.harness import evaluation_config, run_episodes

AGENT = Path(REPO_ROOT) / "experiments" / "results" / "generalist" / "agent.pt"
SIMS = ("single_track", "mujoco")


def episodes(*overrides):
    # FTG reads the noisy LiDAR (env.lidar.noise_std 0.01): its episodes differ by seed
    cfg = compose(["agent=ftg", "track=oval", "sim=single_track", "eval.laps=1", *overrides])
    return [e.to_json() for e in run_episodes(evaluation_config(cfg))[1]]


def test_vector_episodes_are_the_sequential_ones_past_the_first_round():
    """3 episodes in 2 envs: env 0 runs episodes 0 and 2, the second reset with seed + 2."""
    common = ["eval.episodes=3", "eval.time_limit=2.0", "seed=5"]
    one = episodes(*common)
    two = episodes(*common, "eval.num_envs=2")
    assert [e["seed"] for e in one] == [5, 6, 7] and two == one
    assert one[0]["reward"] != one[2]["reward"]  # the seed shows in the episode
    assert all(e["end_reason"] == "time_limit" for e in one)


def run(module: str, args: list[str], out: Path, env=None) -> dict:
    cmd = [sys.executable, "-m", module, *args, f"hydra.run.dir={out}"]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600, env=env)
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads((out / "results.json").read_text())


def ring(folder: Path, name: str, radius: float, points: int = 150) -> None:
    """A circle centerline of 1.1 m half-widths (no raceline)."""
    u = np.linspace(0, 2 * np.pi, points, endpoint=False)
    rows = [f"{radius * np.cos(a):.6f}, {radius * np.sin(a):.6f}, 1.1, 1.1" for a in u]
    text = "# x_m, y_m, w_tr_right_m, w_tr_left_m\n" + "\n".join(rows)
    (folder / f"{name}_centerline.csv").write_text(text)


DREAMER = ["agent=dreamer", f"checkpoint={AGENT}", "eval.laps=1"]


@pytest.mark.integration
@pytest.mark.skipif(not AGENT.is_file(), reason="no shipped generalist in this checkout")
@pytest.mark.parametrize("sim", SIMS)
def test_the_same_evaluation_twice_gives_the_same_results(tmp_path, sim):
    """The generalist's preset: a new generated circuit and a randomised car each episode, the
    latent sampled, LiDAR noise: all drawn from the episode's seed."""
    args = [*DREAMER, "experiments=generalist", f"sim={sim}", "eval.episodes=2"]
    args += ["eval.render_png=false", "eval.time_limit=20.0"]
    first = run("f1exp.evaluate", args, tmp_path / "a")
    again = run("f1exp.evaluate", args, tmp_path / "b")
    assert first == again
    assert first["provenance"]["seeds"] == [0, 1]
    assert first["episodes"][0]["domain"] != first["episodes"][1]["domain"]


@pytest.mark.integration
@pytest.mark.skipif(not AGENT.is_file(), reason="no shipped generalist in this checkout")
@pytest.mark.parametrize("sim", SIMS)
def test_the_same_leaderboard_twice_gives_the_same_results(tmp_path, sim):
    folder = tmp_path / "circuits"
    folder.mkdir()
    ring(folder, "Small", 8.0)
    args = [*DREAMER, "env.speed_scale=8.0", "leaderboard.circuits=[Small]", f"sim={sim}"]
    args += ["leaderboard.seeds=2"]
    env = {**os.environ, "F1EXP_TRACKS": str(folder)}
    first = run("f1exp.leaderboard", args, tmp_path / "a", env)
    again = run("f1exp.leaderboard", args, tmp_path / "b", env)
    assert first == again
    assert first["circuits"][0]["seeds"] == [0, 1] and first["circuits"][0]["runs"] == 2
