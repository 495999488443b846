"""f1exp-eval in a real subprocess drives the shipped generalist (trained under the 8 m/s
envelope) with the default env settings: it adopts the checkpoint's observation contract, and
refuses a command-line override against it, naming the keys."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

AGENT = Path(__file__).resolve().parents[1] / "experiments" / "results" / "generalist" / "agent.pt"
needs_agent = pytest.mark.skipif(not AGENT.is_file(), reason="no shipped generalist here")


def evaluate(tmp_path, *overrides):
    cmd = [sys.executable, "-m", "f1exp.evaluate", "agent=dreamer", f"checkpoint={AGENT}",
           "track=oval", "eval.episodes=1", "eval.laps=1", f"hydra.run.dir={tmp_path}",
           *overrides]  # fmt: skip
    return subprocess.run(cmd, capture_output=True, text=True, timeout=600)


@pytest.mark.integration
@needs_agent
def test_eval_adopts_the_checkpoints_contract(tmp_path):
    done = evaluate(tmp_path)
    assert done.returncode == 0, done.stderr[-3000:]
    log = done.stdout + done.stderr
    assert "env.action.v_max: 5.0 -> 8.0 (from the checkpoint)" in log
    assert "env.speed_scale: 5.0 -> 8.0 (from the checkpoint)" in log
    results = json.loads((tmp_path / "results.json").read_text())
    env = results["provenance"]["config"]["env"]
    assert env["action"]["v_max"] == 8.0 and env["speed_scale"] == 8.0  # what it drove under
    assert results["episodes"][0]["steps"] > 0


@pytest.mark.integration
@needs_agent
def test_eval_refuses_an_override_against_the_checkpoint(tmp_path):
    done = evaluate(tmp_path, "env.action.v_max=5.0", "env.speed_scale=5.0")
    assert done.returncode != 0
    assert "env.speed_scale=5.0 env.action.v_max=5.0: checkpoint" in done.stderr
    assert "the overrides that fit it: env.speed_scale=8.0 env.action.v_max=8.0" in done.stderr
