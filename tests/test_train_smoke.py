"""The trainer end to end in real subprocesses: TensorBoard tags, checkpoint, resume, signals.

The fast set keeps one smoke run and the checks that read it; every further run (evaluations,
the resume, other encoders, signals) is in the integration set (pytest -m integration)."""

import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

REPO = Path(__file__).resolve().parents[1]
REQUIRED_TAGS = {
    "episode/return",
    "episode/length",
    "episode/progress",
    "loss/world_model",
    "loss/actor",
    "loss/critic",
    "world_model/kl",
    "perf/env_steps_per_s",
    "perf/updates_per_s",
    "eval/progress",
    "eval/collision_rate",
}


def train_cmd(run_dir, *overrides):
    return [
        sys.executable,
        "-m",
        "f1exp.train",
        "experiments=smoke",
        f"hydra.run.dir={run_dir}",
        # One thread: two OpenMP threads on a busy 2-core machine wait for each other at every
        # small op (runs 2x to 10x slower); alone they gain nothing here (26-29 s vs 25 s).
        "trainer.torch_threads=1",
        *overrides,
    ]


def scalars(run_dir):
    acc = EventAccumulator(str(run_dir / "tb"), size_guidance={"scalars": 0, "images": 0})
    acc.Reload()
    return acc


def run(cmd, timeout=600):
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    assert done.returncode == 0, done.stderr[-4000:]
    return done


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory):
    run_dir = tmp_path_factory.mktemp("smoke")
    # 38 updates rather than the preset's 300: every part of the trainer runs, in a sixth of
    # the time (the checks need updates, not learning).
    done = run(train_cmd(run_dir, "trainer.train_ratio=8"))
    (run_dir / "console.txt").write_text(done.stderr)  # the progress bar's redraws among them
    return run_dir


def test_the_progress_bar_moves_between_log_points_and_ends_at_the_last_step(smoke_run):
    counts = [int(n) for n in re.findall(r"(\d+)/400 ", (smoke_run / "console.txt").read_text())]
    assert counts[-1] == 400
    assert any(n % 100 for n in counts), counts  # log_every=100: not only 100, 200, 300


def test_smoke_writes_required_tensorboard_tags_and_checkpoint(smoke_run):
    acc = scalars(smoke_run)
    tags = set(acc.Tags()["scalars"])
    assert REQUIRED_TAGS <= tags, f"missing {REQUIRED_TAGS - tags}"
    assert "eval/trajectory" in acc.Tags()["images"]
    assert "config" in " ".join(acc.Tags()["tensors"])  # the composed config as text
    steps = [e.step for e in acc.Scalars("perf/env_steps_per_s")]
    assert steps == sorted(steps) and steps[-1] <= 400
    assert (smoke_run / "checkpoint.pt").stat().st_size > 0


@pytest.mark.integration
@pytest.mark.parametrize(
    "overrides",
    [
        ["encoder=cnn_polar"],
        ["encoder=cnn_bev"],
        ["encoder=conv1d"],
        ["trainer.workers=process"],  # the envs step in 2 worker processes during the updates
    ],
    ids=["cnn_polar", "cnn_bev", "conv1d", "workers"],
)
def test_short_smoke_runs_per_image_encoder_and_with_workers(overrides, tmp_path):
    """The whole trainer once per LiDAR-image encoder (the smoke run above is the MLP's), and
    with worker processes, cut to 200 env steps: prefill, updates, evaluation, checkpoint."""
    short = ["trainer.steps=200", "trainer.prefill_steps=100", "trainer.eval_every=200"]
    short += ["trainer.train_ratio=16"]  # 25 updates
    run(train_cmd(tmp_path, *overrides, *short))
    acc = scalars(tmp_path)
    tags = set(acc.Tags()["scalars"])
    assert {"loss/world_model", "loss/decoder_lidar", "eval/progress"} <= tags
    assert acc.Scalars("train/updates")[-1].value > 0
    assert (tmp_path / "checkpoint.pt").stat().st_size > 0


@pytest.mark.integration
def test_randomised_episodes_log_their_domain(tmp_path):
    """randomize=generalist: every finished episode logs its draw as domain/<parameter>, and
    periodic evaluation on a held-out generator seed (NAME@SEED) runs the nominal car."""
    overrides = ["randomize=generalist", "sim.kinematic_below=0.8", "env.time_limit=1.0"]
    overrides += ["trainer.steps=200", "trainer.prefill_steps=200", "trainer.eval_every=200"]
    overrides += ["trainer.train_after=1000000"]  # no updates: this is about the logs
    overrides += ["trainer.eval.tracks=[train,generator@2147483648]", "eval.time_limit=1.0"]
    run(train_cmd(tmp_path, *overrides))
    acc = scalars(tmp_path)
    tags = set(acc.Tags()["scalars"])
    ranges = {"friction_scale": (0.75, 1.1), "latency_steps": (0, 2)}
    for name, (low, high) in ranges.items():
        values = [e.value for e in acc.Scalars(f"domain/{name}")]
        assert len(values) >= 4 and all(low <= v <= high for v in values), name
        assert len(set(values)) > 1  # a new draw each episode
    assert {"eval_generator@2147483648/progress", "eval_all/progress"} <= tags


EVALUATE = [sys.executable, "-m", "f1exp.evaluate", "agent=dreamer", "experiments=smoke"]


@pytest.fixture(scope="module")
def evaluated(smoke_run, tmp_path_factory):
    """f1exp-eval of the smoke run's checkpoint on the CPU: (its checkpoint, its results)."""
    import json

    out = tmp_path_factory.mktemp("evaluated")
    path = smoke_run / "checkpoint.pt"
    run([*EVALUATE, f"checkpoint={path}", "eval.episodes=1", "device=cpu",
         f"hydra.run.dir={out}"])  # fmt: skip
    return path, json.loads((out / "results.json").read_text())


@pytest.mark.integration
def test_trained_agent_evaluates_and_refuses_other_observations(evaluated, tmp_path):
    path, results = evaluated
    assert len(results["episodes"]) == 1 and results["episodes"][0]["steps"] > 0
    bad = [*EVALUATE, f"checkpoint={path}", "env.lidar.downsample=20", f"hydra.run.dir={tmp_path}"]
    done = subprocess.run(bad, capture_output=True, text=True, timeout=300)
    assert done.returncode != 0 and "env.lidar.downsample" in done.stderr


@pytest.mark.integration
def test_evaluation_records_its_provenance_and_honours_the_device(evaluated, tmp_path):
    import hashlib

    import torch

    path, results = evaluated
    record = results["provenance"]
    assert record["agent"] == "dreamer" and record["device"] == "cpu"
    assert record["checkpoint"]["path"] == str(path.resolve())
    assert record["checkpoint"]["sha256"] == hashlib.sha256(path.read_bytes()).hexdigest()
    assert record["track"] == "oval" and record["sim"] == "single_track"
    assert record["f1exp_version"] and len(record["git_commit"] or "x" * 40) == 40
    saved = torch.load(path, weights_only=True, mmap=True)["config"]
    assert record["config"]["model"] == saved["model"]  # the agent's own, as evaluated
    assert record["config"]["eval"]["episodes"] == 1
    if not torch.cuda.is_available():  # device=cuda is passed on, not ignored: it fails here
        gpu = [*EVALUATE, f"checkpoint={path}", "eval.episodes=1", "device=cuda"]
        done = subprocess.run([*gpu, f"hydra.run.dir={tmp_path}"],
                              capture_output=True, text=True, timeout=300)  # fmt: skip
        assert done.returncode == 2 and "CUDA" in done.stderr


def test_the_best_evaluation_is_kept(smoke_run):
    import torch

    best = torch.load(smoke_run / "best.pt", weights_only=True)
    assert "replay" not in best and best["evaluation"]["mean_progress"] >= 0
    assert best["counters"]["seconds"] > 0  # its own training time, taken when it was saved
    evals = [e.value for e in scalars(smoke_run).Scalars("eval/progress")]
    assert best["evaluation"]["mean_progress"] == pytest.approx(max(evals), rel=1e-6)


@pytest.mark.integration
def test_the_best_evaluation_drives(smoke_run, tmp_path):
    run([*EVALUATE, f"checkpoint={smoke_run / 'best.pt'}", "eval.episodes=1",
         "eval.render_png=false", f"hydra.run.dir={tmp_path}"])  # fmt: skip
    assert (tmp_path / "results.json").exists()


@pytest.mark.integration
def test_resume_continues_step_counter_and_curves(smoke_run, tmp_path):
    run_dir = tmp_path / "run"  # a copy: the other tests read the smoke run as it was trained
    shutil.copytree(smoke_run, run_dir)
    record = (run_dir / ".hydra" / "config.yaml").read_text()
    before = max(e.step for e in scalars(run_dir).Scalars("perf/env_steps_per_s"))
    evals_before = [e.step for e in scalars(run_dir).Scalars("eval/progress")]
    done = run([sys.executable, "-m", "f1exp.train", f"resume={run_dir}", "trainer.steps=600",
                "trainer.torch_threads=2", "seed=5"])  # fmt: skip
    log = done.stdout + done.stderr
    # The machine's settings apply to the resumed run (the run's own: 1 thread); the run's own
    # ones stay (seed)
    assert "torch threads: 2" in log and "ignoring overrides ['seed=5']" in log, log[-3000:]
    acc = scalars(run_dir)
    steps = [e.step for e in acc.Scalars("perf/env_steps_per_s")]
    assert max(steps) > before and max(steps) <= 600
    assert len(steps) == len(set(steps))  # no step logged twice: the curve continues
    # Every point up to and including the checkpoint's step (400) is kept.
    evals = [e.step for e in acc.Scalars("eval/progress")]
    assert evals[: len(evals_before)] == evals_before and max(evals) == 600
    # The run's own record is untouched; the resume records its overrides beside it.
    assert (run_dir / ".hydra" / "config.yaml").read_text() == record
    resumes = list((run_dir / ".hydra").glob("resumed_*/overrides.yaml"))
    assert len(resumes) == 1 and "trainer.steps=600" in resumes[0].read_text()


def wait_for_checkpoint(run_dir, proc, timeout=300):
    ckpt = run_dir / "checkpoint.pt"
    deadline = time.time() + timeout
    while not ckpt.exists() and time.time() < deadline and proc.poll() is None:
        time.sleep(0.2)
    assert ckpt.exists(), "no checkpoint written"
    return ckpt


UV = os.environ.get("UV") or shutil.which("uv")  # `uv run` tells its children where it is


@pytest.mark.integration
@pytest.mark.parametrize(
    ("signum", "under_uv", "agent"),
    [
        (signal.SIGTERM, False, "dreamer"),
        (signal.SIGINT, False, "dreamer"),
        (signal.SIGINT, True, "dreamer"),
        (signal.SIGTERM, False, "sac"),  # the stable-baselines3 learners, their buffer included
    ],
    ids=["SIGTERM", "SIGINT", "ctrl_c_under_uv_run", "SIGTERM_sac"],
)
def test_a_signal_checkpoints_and_exits_with_one_line(tmp_path, signum, under_uv, agent):
    """ctrl_c_under_uv_run: the README's `uv run f1exp-train` and a terminal's Ctrl-C, i.e.
    SIGINT to the whole process group, uv included (which forwards a second copy)."""
    import torch

    if under_uv and UV is None:
        pytest.skip("uv is not on PATH")
    run_dir = tmp_path / "stopped"
    cmd = train_cmd(run_dir, f"agent={agent}", "trainer.steps=100000",
                    "trainer.checkpoint_every=100", "trainer.eval_every=100")  # fmt: skip
    if under_uv:
        cmd = [UV, "run", "--no-sync", "python", *cmd[1:]]
    proc = subprocess.Popen(
        cmd,
        stderr=subprocess.PIPE,
        stdout=subprocess.DEVNULL,
        text=True,
        cwd=REPO,
        start_new_session=under_uv,  # a process group of its own, as a terminal's job has
    )
    ckpt = wait_for_checkpoint(run_dir, proc)
    time.sleep(2.0)  # past the periodic checkpoint, into updates
    if under_uv:
        os.killpg(proc.pid, signum)
    else:
        proc.send_signal(signum)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 128 + signum, err[-3000:]
    name = signal.Signals(signum).name
    lines = [line for line in err.splitlines() if "stopped by" in line]
    assert len(lines) == 1 and f"f1exp-train: stopped by {name} at env step" in lines[0], err
    assert "error" not in lines[0] and "Traceback" not in err
    stopped_at = int(lines[0].split("env step ")[1].split(":")[0])
    saved = torch.load(ckpt, weights_only=True)["counters"]
    assert saved["step"] == stopped_at > 100  # the checkpoint of the moment it stopped
    # The HParams summary with the latest evaluation (add_hparams writes its metrics as scalars)
    assert "hparam/mean_progress" in scalars(run_dir).Tags()["scalars"]


@pytest.mark.integration
def test_the_weights_export_keeps_the_agent_and_drops_the_run(smoke_run, tmp_path):
    import torch

    out = tmp_path / "agent.pt"
    run([sys.executable, "-m", "f1exp.dreamer.checkpoint", "--weights-only",
         str(smoke_run / "checkpoint.pt"), str(out)])  # fmt: skip
    full = torch.load(smoke_run / "checkpoint.pt", weights_only=True)
    slim = torch.load(out, weights_only=True)
    assert set(slim) == {"format", "config", "contract", "counters", "agent"}
    assert "optimizer" not in slim["agent"] and slim["config"] == full["config"]
    assert slim["contract"] == full["contract"]  # what the weights read and act on ships too
    weights, saved = slim["agent"]["modules"], full["agent"]["modules"]
    assert weights.keys() == saved.keys()
    assert all(torch.equal(weights[k], saved[k]) for k in saved)
    assert out.stat().st_size < (smoke_run / "checkpoint.pt").stat().st_size / 2
    best = torch.load(smoke_run / "best.pt", weights_only=True)
    assert "optimizer" not in best["agent"]  # best.pt is weights only too
