"""The sweep report from runs written as the trainer writes them: run.json records and real
TensorBoard event files, read back; numbers checked against hand-computed interquartile
means, and no interval from fewer than 3 runs."""

import csv
import subprocess
import sys

import pytest
from omegaconf import OmegaConf
from torch.utils.tensorboard import SummaryWriter

from f1exp import run_record
from f1exp.sweep.report import Bootstrap, write_report
from f1exp.sweep.runs import find_runs


def make_run(folder, status, encoder, seed, curves, details=None, error=None, lr=1e-4):
    folder.mkdir(parents=True)
    overrides = [f"encoder={encoder}", f"seed={seed}"]
    run_record.start(folder, "f1exp-train", overrides, {"encoder": encoder}, {"num": seed})
    if status != "running":
        run_record.finish(folder, status, objective=(details or {}).get("mean_progress"),
                          details=details or {}, error=error)  # fmt: skip
    (folder / ".hydra").mkdir()
    OmegaConf.save(OmegaConf.create({"agent": {"opt": {"lr": lr}}}), folder / ".hydra/config.yaml")
    writer = SummaryWriter(str(folder / "tb"))
    for tag, points in curves.items():
        for step, value in points:
            writer.add_scalar(tag, value, step)
    writer.close()


@pytest.fixture
def sweep(tmp_path):
    root = tmp_path / "sweep"
    make_run(root / "0_mlp_s0", "completed", "mlp", 0, {
        "eval/progress": [(1000, 0.2), (2000, 1.0), (3000, 1.5)],
        "eval/collision_rate": [(1000, 1.0), (2000, 0.0), (3000, 0.0)],
        "eval/first_lap_minutes": [(2000, 4.0)],
        "perf/updates_per_s": [(1000, 0.0), (2000, 2.0), (3000, 4.0)],
    }, {"mean_progress": 1.5, "mean_lap_time": 30.0, "collision_rate": 0.0})  # fmt: skip
    make_run(root / "1_mlp_s1", "completed", "mlp", 1, {
        "eval/progress": [(1000, 0.5), (2000, 0.8), (3000, 1.2)],
        "eval/collision_rate": [(1000, 1.0), (2000, 1.0), (3000, 0.0)],
        "eval/first_lap_minutes": [(3000, 6.0)],
        "perf/updates_per_s": [(1000, 2.0), (2000, 2.0), (3000, 2.0)],
    }, {"mean_progress": 1.2, "mean_lap_time": 34.0, "collision_rate": 0.0}, lr=3e-4)  # fmt: skip
    make_run(root / "2_conv_s0", "failed", "conv1d", 0, {}, error="ValueError: boom")
    make_run(root / "3_conv_s1", "running", "conv1d", 1, {"eval/progress": [(1000, 0.1)]})
    return root


def test_groups_means_intervals_and_the_runs_that_did_not_finish(sweep, tmp_path):
    runs = find_runs([sweep])
    assert [r.status for r in runs] == ["completed", "completed", "failed", "running"]
    paths = write_report(runs, "encoder", tmp_path / "out", Bootstrap(0.95, 2000, 0))
    text = paths["markdown"].read_text()
    mlp = next(line for line in text.splitlines() if line.startswith("| mlp "))
    cells = [c.strip() for c in mlp.strip("|").split("|")]
    assert cells[1] == "2 of 2"
    # two seeds: their values, no interval (a bootstrap of two values only restates them)
    assert cells[2] == "1.50, 1.20 (n < 3: no interval)"
    assert cells[3] == "30.0, 34.0 (n < 3: no interval) (2 lapped)"
    assert cells[4] == "2,000, 3,000 (n < 3: no interval) (2 of 2)"  # a lap, no collision
    assert cells[5] == "4.0, 6.0 (n < 3: no interval)"
    assert cells[6] == "3.00, 2.00 (n < 3: no interval)"  # the updates/s logged while updating
    conv = next(line for line in text.splitlines() if line.startswith("| conv1d "))
    assert "0 of 2" in conv
    assert "| 2_conv_s0 | failed | None | ValueError: boom |" in text
    assert "| 3_conv_s1 | running | 1000 | no end recorded" in text
    rows = list(csv.DictReader(paths["csv"].open()))
    assert [(r["run"], r["status"], r["group"]) for r in rows] == [
        ("0_mlp_s0", "completed", "mlp"), ("1_mlp_s1", "completed", "mlp"),
        ("2_conv_s0", "failed", "conv1d"), ("3_conv_s1", "running", "conv1d"),
    ]  # fmt: skip
    assert paths["png"].stat().st_size > 10_000
    assert paths["profile"].stat().st_size > 10_000


def test_three_seeds_give_the_iqm_and_its_interval(tmp_path):
    root = tmp_path / "sweep"
    for seed, final in enumerate([0.4, 1.0, 1.6, 9.0]):  # IQM of 4: the mean of the middle 2
        make_run(root / f"{seed}_s{seed}", "completed", "mlp", seed,
                 {"eval/progress": [(1000, final / 2), (2000, final)]},
                 {"mean_progress": final})  # fmt: skip
    paths = write_report(find_runs([root]), "encoder", tmp_path / "out", Bootstrap(0.95, 2000, 0))
    mlp = next(line for line in paths["markdown"].read_text().splitlines() if "| mlp " in line)
    cell = [c.strip() for c in mlp.strip("|").split("|")][2]
    iqm, interval = cell.split(" ", 1)
    assert iqm == "1.30"  # (1.0 + 1.6) / 2: the outliers 0.4 and 9.0 trimmed
    low, high = (float(v) for v in interval.strip("[]").split(", "))
    assert 0.4 <= low <= 1.3 <= high <= 9.0


def test_default_groups_are_the_runs_that_differ_only_in_seed(sweep, tmp_path):
    paths = write_report(find_runs([sweep]), None, tmp_path / "out", Bootstrap(0.95, 100, 0))
    groups = {r["group"] for r in csv.DictReader(paths["csv"].open())}
    assert groups == {"encoder=mlp", "encoder=conv1d"}


def test_a_config_key_groups_by_the_runs_original_config(sweep, tmp_path):
    runs = find_runs([sweep / "0_mlp_s0", sweep / "1_mlp_s1"])
    paths = write_report(runs, "agent.opt.lr", tmp_path / "out", Bootstrap(0.95, 100, 0))
    assert {r["group"] for r in csv.DictReader(paths["csv"].open())} == {"0.0001", "0.0003"}
    with pytest.raises(ValueError, match="no such config group or key"):
        write_report(runs, "agent.opt.nope", tmp_path / "out", Bootstrap(0.95, 100, 0))


def test_a_continued_run_keeps_what_it_was_started_as(tmp_path):
    run_record.start(tmp_path, "f1exp-train", ["encoder=mlp", "seed=0"], {"encoder": "mlp"}, {})
    run_record.finish(tmp_path, "stopped", error="stopped by SIGUSR2")
    run_record.start(tmp_path, "f1exp-train", ["resume=x"], {"encoder": "ignored"}, {"pid": 7})
    record = run_record.read(tmp_path)
    assert record["status"] == "running" and record["error"] is None
    assert record["overrides"] == ["encoder=mlp", "seed=0"]
    assert record["choices"] == {"encoder": "mlp"}
    assert record["continued"][0]["overrides"] == ["resume=x"] and record["continued"][0]["pid"]
    run_record.finish(tmp_path, "completed", objective=1.0)
    assert run_record.read(tmp_path)["status"] == "completed"
    with pytest.raises(ValueError, match="run status"):
        run_record.finish(tmp_path, "done")


@pytest.mark.integration
def test_the_command_prints_the_table_and_names_a_bad_folder(sweep, tmp_path):
    cmd = [sys.executable, "-m", "f1exp.report", str(sweep), "--group", "encoder",
           "--out", str(tmp_path / "r"), "--resamples", "200"]  # fmt: skip
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "| mlp | 2 of 2 |" in done.stdout and (tmp_path / "r" / "runs.csv").exists()
    empty = tmp_path / "empty"
    empty.mkdir()
    bad = subprocess.run([sys.executable, "-m", "f1exp.report", str(empty)],
                         capture_output=True, text=True, timeout=120)  # fmt: skip
    assert bad.returncode == 2 and "no runs" in bad.stderr and len(bad.stderr.splitlines()) == 1
    (empty / "run.json").write_text("{not json")
    broken = subprocess.run([sys.executable, "-m", "f1exp.report", str(empty)],
                            capture_output=True, text=True, timeout=120)  # fmt: skip
    assert broken.returncode == 2 and "run.json: not a run record" in broken.stderr


def test_groups_are_compared_at_equal_env_steps_and_at_equal_minutes(tmp_path):
    """A learner slow per env step (2 evaluations in 10 minutes) against a fast one (10 in 10):
    at the 2,000 steps both reached, and at the 10 minutes both reached, each run's last
    evaluation by then is the one compared."""
    root = tmp_path / "sweep"
    for seed in range(3):
        make_run(root / f"slow_s{seed}", "completed", "slow", seed, {
            "eval/progress": [(1000, 0.5), (2000, 1.2 + seed / 10)],
            "eval/collision_rate": [(1000, 1.0), (2000, 0.0)],
            "eval/lap_time": [(2000, 30.0 + seed)],
            "eval/minutes": [(1000, 5.0), (2000, 10.0)],
        }, {"mean_progress": 1.2 + seed / 10, "step": 2000, "minutes": 10.0 + seed})  # fmt: skip
        make_run(root / f"fast_s{seed}", "completed", "fast", seed, {
            "eval/progress": [(1000 * k, 0.2 * k + seed / 10) for k in range(1, 11)],
            "eval/collision_rate": [(1000 * k, 1.0 if k < 6 else 0.0) for k in range(1, 11)],
            "eval/lap_time": [(1000 * k, 40.0 - k) for k in range(6, 11)],
            "eval/minutes": [(1000 * k, 1.0 * k) for k in range(1, 11)],
        })  # fmt: skip
    paths = write_report(find_runs([root]), "encoder", tmp_path / "out", Bootstrap(0.95, 500, 0))
    text = paths["markdown"].read_text()
    steps_part = text.split("### At equal env steps: 2,000")[1].split("###")[0]
    minutes_part = text.split("### At equal training minutes: 10.0")[1].split("##")[0]

    def cells(part, group):
        line = next(x for x in part.splitlines() if x.startswith(f"| {group} "))
        return [c.strip() for c in line.strip("|").split("|")]

    slow = next(x for x in text.splitlines() if x.startswith("| slow "))
    # env steps per second of training: 2,000 in 10, 11 and 12 minutes
    assert slow.strip("|").split("|")[7].strip().startswith(f"{2000 / 660:.1f} [")
    fast, slow = cells(steps_part, "fast"), cells(steps_part, "slow")
    assert fast[1].startswith("2,000 [") and fast[2].startswith("0.50 [")  # 0.4, 0.5, 0.6
    assert (fast[3], fast[4]) == ("no lap", "0 of 3")
    assert slow[2].startswith("1.30 [") and slow[3].startswith("31.0 [") and slow[4] == "3 of 3"
    fast = cells(minutes_part, "fast")
    assert fast[1].startswith("10,000 [") and fast[2].startswith("2.10 [")  # 2.0, 2.1, 2.2
    assert fast[3].startswith("30.0 [") and fast[4] == "3 of 3"
    assert cells(minutes_part, "slow")[1].startswith("2,000 [")


def test_the_equal_step_is_one_every_run_evaluated_at():
    """A run cut by a time budget ends with a final evaluation at its own odd step (2,480): the
    comparison is at the grid's 2,000, not at 2,480 with the other run's 2,000 beside it."""
    from f1exp.sweep.matched import Point, common_budget

    def run(steps):
        return [Point(s, s / 100, 1.0, 0.0, 30.0) for s in steps]

    step, minutes = common_budget([run([1000, 2000, 2480]), run([1000, 2000, 3000])])
    assert step == 2000 and minutes == 24.8
    assert common_budget([run([1000, 2480]), run([1500, 3000])]) == (2480, 24.8)
