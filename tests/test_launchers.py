"""Sweeps through Hydra's launcher and sweeper plugins, as real jobs: side by side (joblib),
through submitit's local executor (the SLURM code path) with a requeue, as Ray tasks, and an
Optuna search; a failing job leaves the others under every launcher. The sweeps are in the
integration set (pytest -m integration); composing the search presets is in the fast one."""

import importlib.util
import json
import os
import signal
import subprocess
import sys
import time
from datetime import datetime

import pytest
from omegaconf import OmegaConf

from f1exp.config import cores

SMOKE = ["experiments=smoke", "trainer.steps=200", "trainer.prefill_steps=100"]
SMOKE += ["trainer.eval_every=200"]
# quick jobs: follow-the-gap driving one short lap of the oval
EVAL = ["agent=ftg", "track=oval", "track.straight_length=4.0", "sim=single_track"]
EVAL += ["eval.episodes=1", "eval.laps=1", "eval.render_png=false"]
HAS_RAY = importlib.util.find_spec("ray") is not None
LAUNCHERS = {
    "basic": [],
    "joblib": ["hydra/launcher=joblib"],
    "submitit_local": ["hydra/launcher=submitit_local"],
    "ray": ["hydra/launcher=ray"],
}


def log_span(log):
    """(first, last) timestamp of a job's log lines: [2026-12-15 01:29:04,347][...]."""
    stamps = [line[1:24] for line in log.read_text().splitlines() if line.startswith("[20")]
    parse = [datetime.strptime(s, "%Y-%m-%d %H:%M:%S,%f") for s in stamps]
    return parse[0], parse[-1]


def multirun(entry, args, folder, timeout=600):
    cmd = [sys.executable, "-m", entry, "-m", *args, f"hydra.sweep.dir={folder}"]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def records(folder):
    return {p.parent.name: json.loads(p.read_text()) for p in folder.glob("*/run.json")}


@pytest.mark.integration
def test_joblib_runs_jobs_side_by_side_sharing_the_cores(tmp_path):
    done = multirun("f1exp.train", ["hydra/launcher=joblib", *SMOKE, "seed=0,1"], tmp_path)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "deprecated" not in done.stderr  # the schema-matching warning is ours to silence
    logs = sorted(tmp_path.glob("*/train.log"))
    assert len(logs) == 2
    for log in logs:  # n_jobs = cores by default, so cores // n_jobs threads each
        assert f"torch threads: {max(1, cores() // min(2, cores()))}" in log.read_text()
        assert (log.parent / "checkpoint.pt").exists()
    (a0, a1), (b0, b1) = (log_span(log) for log in logs)
    assert a0 < b1 and b0 < a1, "the two jobs did not overlap in time"
    for record in records(tmp_path).values():  # f1exp-train returns trainer.objective to Hydra
        assert record["status"] == "completed" and record["details"]["step"] == 200
        assert record["objective"] == record["details"]["mean_progress"]
    assert (tmp_path / "report.md").exists() and (tmp_path / "runs.csv").exists()


@pytest.mark.integration
def test_ctrl_c_on_a_joblib_sweep_stops_every_job_cleanly(tmp_path):
    # long runs, checkpointed early: both jobs are mid-run when the terminal's Ctrl-C comes
    job = ["experiments=smoke", "trainer.torch_threads=1", "trainer.steps=100000",
           "trainer.prefill_steps=100000", "trainer.eval_every=100000",
           "trainer.checkpoint_every=100", "seed=0,1"]  # fmt: skip
    cmd = [sys.executable, "-m", "f1exp.train", "-m", "hydra/launcher=joblib", *job,
           f"hydra.sweep.dir={tmp_path}"]  # fmt: skip
    sweep = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             start_new_session=True)  # fmt: skip
    try:
        deadline = time.time() + 600
        while len(list(tmp_path.glob("*/checkpoint.pt"))) < 2:  # both jobs in their loop
            assert sweep.poll() is None, sweep.stderr.read()[-3000:]
            assert time.time() < deadline, "no checkpoints within 10 minutes"
            time.sleep(0.5)
        os.killpg(sweep.pid, signal.SIGINT)  # what a terminal's Ctrl-C does: the whole group
        _, err = sweep.communicate(timeout=300)
    finally:
        if sweep.poll() is None:
            os.killpg(sweep.pid, signal.SIGKILL)
    assert sweep.returncode == 128 + signal.SIGINT, err[-3000:]
    assert "Traceback" not in err and "leaked semaphore" not in err, err[-3000:]
    runs = records(tmp_path)
    assert len(runs) == 2
    for name, record in runs.items():
        assert record["status"] == "stopped", (name, record)
        assert record["error"].startswith("stopped by SIGINT at env step ")
        assert (tmp_path / name / "checkpoint.pt").is_file()
    lines = [line for line in err.splitlines() if line.startswith("f1exp-train: stopped by")]
    assert len(lines) == 2  # one line each
    assert "sweep stopped by SIGINT: 2 of 2 jobs stopped with a checkpoint" in err
    assert (tmp_path / "report.md").exists()
    assert not list(tmp_path.glob("*,*"))  # job folders without commas


@pytest.mark.integration
@pytest.mark.parametrize("launcher", list(LAUNCHERS))
def test_a_failing_job_leaves_the_others_and_the_report_marks_it(launcher, tmp_path):
    if launcher == "ray" and not HAS_RAY:
        pytest.skip("Ray is an extra: uv sync --extra ray")
    done = multirun("f1exp.evaluate", [*LAUNCHERS[launcher], *EVAL,
                    "eval.objective=progress,bogus,lap_time"], tmp_path)  # fmt: skip
    assert done.returncode != 0  # the sweep says a job failed ...
    runs = records(tmp_path)
    status = {name.split("_")[0]: r["status"] for name, r in runs.items()}
    assert status == {"0": "completed", "1": "failed", "2": "completed"}, done.stderr[-3000:]
    failed = next(r for r in runs.values() if r["status"] == "failed")
    assert "eval.objective must be one of" in failed["error"]
    lap = next(r for r in runs.values() if r["details"].get("objective_name") == "lap_time")
    assert lap["objective"] == lap["details"]["mean_lap_time"] > 0  # ... after the others ran
    report = (tmp_path / "report.md").read_text()
    assert "| failed |" in report and "eval.objective must be one of" in report


@pytest.mark.integration
def test_submitit_local_job_checkpoints_on_sigusr2_is_requeued_and_resumes(tmp_path):
    job = ["experiments=smoke", "trainer.steps=200", "trainer.checkpoint_every=100",
           "trainer.train_ratio=16", "seed=0"]  # fmt: skip
    cmd = [sys.executable, "-m", "f1exp.train", "-m", "hydra/launcher=submitit_local", *job,
           f"hydra.sweep.dir={tmp_path}"]  # fmt: skip
    sweep = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             start_new_session=True)  # fmt: skip
    try:
        deadline = time.time() + 600
        while not list(tmp_path.glob("*/checkpoint.pt")):  # the first periodic checkpoint
            assert sweep.poll() is None, sweep.stderr.read()[-3000:]
            assert time.time() < deadline, "no checkpoint within 10 minutes"
            time.sleep(0.5)
        run = next(tmp_path.glob("*/checkpoint.pt")).parent
        pid = json.loads((run / "run.json").read_text())["job"]["pid"]
        os.kill(pid, signal.SIGUSR2)  # what SLURM sends signal_delay_s before the time limit
        out, err = sweep.communicate(timeout=900)
    finally:  # the sweep and the job processes submitit started
        if sweep.poll() is None:
            os.killpg(sweep.pid, signal.SIGKILL)
    assert sweep.returncode == 0, err[-3000:]
    record = json.loads((run / "run.json").read_text())
    assert record["status"] == "completed" and record["details"]["step"] == 200
    assert len(record["continued"]) == 1 and record["continued"][0]["pid"] != pid
    assert record["overrides"] == job  # what the run is
    log = (run / "train.log").read_text()
    job_err = "".join(p.read_text() for p in tmp_path.glob(".submitit/*/*_log.err"))
    stopped = int(job_err.split("stopped by SIGUSR2 at env step ")[1].split(":")[0])
    assert f"at env step {stopped} (" in log.split("resumed ")[1]  # no step lost but the last
    assert OmegaConf.load(run / ".hydra/overrides.yaml") == job
    requeued = list((run / ".hydra").glob("requeued_*/overrides.yaml"))
    assert len(requeued) == 1 and any("resume=" in o for o in OmegaConf.load(requeued[0]))
    assert "ignoring overrides" not in log  # the repeated sweep overrides are no news


@pytest.mark.integration
@pytest.mark.skipif(not HAS_RAY, reason="Ray is an extra: uv sync --extra ray")
def test_ray_runs_training_jobs_as_tasks(tmp_path):
    done = multirun("f1exp.train", ["hydra/launcher=ray", *SMOKE, "seed=0,1"], tmp_path)
    assert done.returncode == 0, done.stderr[-3000:]
    runs = records(tmp_path)
    assert len(runs) == 2 and all(r["status"] == "completed" for r in runs.values())
    assert all(r["job"]["launcher"] == "RayLauncher" for r in runs.values())
    for log in tmp_path.glob("*/train.log"):  # each task reserves one core: one thread
        assert "torch threads: 1" in log.read_text()


@pytest.mark.integration
def test_optuna_search_records_every_trial_and_goes_on_after_a_failed_one(tmp_path):
    # two speeds x two lap counts, laps=0 invalid; the seeded sampler draws the same trials
    # every run (optuna's GridSampler cannot take a failed last trial in the plugin 1.3.0)
    fixed = [o for o in EVAL if not o.startswith("eval.laps=")]
    args = ["hydra/sweeper=optuna", "hydra/sweeper/sampler=random", *fixed,
            "hydra.sweeper.sampler.seed=0", "hydra.sweeper.n_trials=6",
            "hydra.sweeper.direction=minimize", "hydra.sweeper.max_failure_rate=1.0",
            "eval.objective=lap_time", "agent.policy.speed_max=choice(3.0, 4.0)",
            "eval.laps=choice(1, 0)"]  # fmt: skip
    done = multirun("f1exp.evaluate", args, tmp_path)
    assert done.returncode == 0, done.stderr[-3000:]
    runs = records(tmp_path).values()
    assert len(runs) == 6
    failed = [r for r in runs if r["status"] == "failed"]
    completed = [r for r in runs if r["status"] == "completed"]
    assert failed and completed and all("eval.laps=0" in r["overrides"] for r in failed)
    assert all("eval.laps=0: must be an integer >= 1" in r["error"] for r in failed)
    best = OmegaConf.load(tmp_path / "optimization_results.yaml")
    fastest = min(completed, key=lambda r: r["objective"])
    assert best.best_value == fastest["objective"]
    assert "agent.policy.speed_max=4.0" in fastest["overrides"]  # faster car, shorter lap
    assert best.best_params["agent.policy.speed_max"] == 4.0
    assert "| failed |" in (tmp_path / "report.md").read_text()


@pytest.mark.parametrize("preset", ["search", "search_ftg"])
def test_search_presets_compose_an_optuna_study(preset):
    cmd = [sys.executable, "-m", "f1exp.train", f"sweeps={preset}", "--cfg", "hydra"]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    hydra = OmegaConf.create(done.stdout).hydra
    assert hydra.sweeper._target_.endswith("OptunaSweeper") and hydra.mode == "MULTIRUN"
    assert hydra.sweeper.sampler._target_ == "optuna.samplers.TPESampler"
    assert hydra.sweeper.max_failure_rate == 1.0 and len(hydra.sweeper.params) >= 3
