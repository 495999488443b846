"""The entry points under a user's mistakes, in real subprocesses: one line naming the key,
file or value on stderr, exit status 2, no traceback, no run folder left behind."""

import subprocess
import sys

import pytest


def run(module, *args, cwd=None):
    cmd = [sys.executable, "-m", module, *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300, cwd=cwd)


def one_line_error(done, *names):
    assert done.returncode == 2, done.stderr[-2000:]
    lines = [line for line in done.stderr.splitlines() if "error:" in line]
    assert len(lines) == 1, done.stderr[-2000:]
    assert "Traceback" not in done.stderr
    for name in names:
        assert name in lines[0], lines[0]
    return lines[0]


# Each case a Python process of its own: the fast set keeps one, the integration set the rest.
INTEGRATION = pytest.mark.integration


@pytest.mark.parametrize(
    ("override", "names"),
    [
        ("trainer.steps=abc", ["trainer.steps", "abc"]),
        pytest.param("env.lidar.fov=abc", ["env.lidar.fov", "abc"], marks=INTEGRATION),
        pytest.param("trainer.num_envs=0", ["trainer.num_envs", ">= 1"], marks=INTEGRATION),
        pytest.param("track=csv", ["track.path"], marks=INTEGRATION),
    ],
)
def test_bad_config_values_are_one_line_and_leave_no_run_folder(tmp_path, override, names):
    run_dir = tmp_path / "run"
    done = run("f1exp.train", override, f"hydra.run.dir={run_dir}")
    one_line_error(done, *names)
    assert not run_dir.exists()


@pytest.mark.integration
def test_a_bad_track_file_names_the_file_and_line(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("# x_m, y_m, w_tr_right_m, w_tr_left_m\n0, 0, 1, 1\n1, oops, 1, 1\n")
    run_dir = tmp_path / "run"
    done = run("f1exp.evaluate", "agent=ftg", "track=csv", f"track.path={bad}",
               f"hydra.run.dir={run_dir}")  # fmt: skip
    one_line_error(done, str(bad))
    assert not run_dir.exists()


@pytest.mark.integration
def test_missing_and_corrupt_checkpoints(tmp_path):
    corrupt = tmp_path / "corrupt.pt"
    corrupt.write_bytes(b"PK\x03\x04 not really a zip")
    for path, says in ((tmp_path / "absent.pt", "not found"), (corrupt, "corrupt")):
        run_dir = tmp_path / f"run_{path.stem}"
        done = run("f1exp.evaluate", "agent=dreamer", f"checkpoint={path}",
                   f"hydra.run.dir={run_dir}")  # fmt: skip
        one_line_error(done, str(path), says)
        assert not run_dir.exists()


@pytest.mark.integration
def test_resume_of_a_missing_run_creates_nothing(tmp_path):
    missing = tmp_path / "runs" / "typo"
    done = run("f1exp.train", f"resume={missing}", cwd=tmp_path)
    one_line_error(done, str(missing))
    assert not (tmp_path / "runs").exists()


@pytest.mark.integration
@pytest.mark.parametrize("entry", ["f1exp.evaluate", "f1exp.leaderboard", "f1exp.ros.drive"])
def test_eval_refuses_overrides_a_checkpoint_would_ignore(tmp_path, entry):
    ckpt = tmp_path / "agent.pt"
    ckpt.write_bytes(b"")  # refused before the file is read
    done = run(entry, "agent=dreamer", f"checkpoint={ckpt}", "encoder=cnn_polar",
               "model=size12m", "agent.opt.lr=1", f"hydra.run.dir={tmp_path / 'run'}")  # fmt: skip
    one_line_error(done, "encoder=cnn_polar", "model=size12m", "agent.opt.lr=1")


@pytest.mark.integration
def test_the_debug_switch_shows_the_traceback(tmp_path):
    cmd = [sys.executable, "-m", "f1exp.train", "trainer.steps=abc", f"hydra.run.dir={tmp_path}"]
    env = {**__import__("os").environ, "F1EXP_DEBUG": "1"}
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=env)
    assert done.returncode != 0 and "Traceback" in done.stderr
