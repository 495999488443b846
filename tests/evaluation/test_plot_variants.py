"""experiments/plot_variants.py: snapshot tables read back sorted by step, bad tables named, and
the script run in a subprocess writes its figure."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "experiments" / "plot_variants.py"


@pytest.fixture
def script(experiment_script):
    return experiment_script("plot_variants")


def _table(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def test_a_curve_is_read_in_step_order_from_either_step_column(tmp_path, script):
    a = _table(tmp_path / "a.csv", "env_steps,raw_mujoco_clean\n30000,4\n25000,1\n")
    b = _table(tmp_path / "b.csv", "step,clean_circuits\n50332,1\n147376,14\n70332,2\n")
    assert script.read_curve(a, "raw_mujoco_clean") == ([25000, 30000], [1.0, 4.0])
    assert script.read_curve(b, "clean_circuits") == ([50332, 70332, 147376], [1.0, 2.0, 14.0])


def test_a_table_without_the_column_or_a_step_is_named(tmp_path, script):
    a = _table(tmp_path / "a.csv", "step,clean_circuits\n1,2\n")
    with pytest.raises(ValueError, match=r"a\.csv: no column 'clean'"):
        script.read_curve(a, "clean")
    b = _table(tmp_path / "b.csv", "minutes,clean_circuits\n1,2\n")
    with pytest.raises(ValueError, match=r"b\.csv: no step column"):
        script.read_curve(b, "clean_circuits")


def test_the_script_writes_one_panel_per_simulator(tmp_path):
    t = _table(tmp_path / "t.csv", "env_steps,mj,st\n10000,1,2\n20000,3,5\n")
    out = tmp_path / "v.png"
    args = [sys.executable, str(SCRIPT), "--out", str(out)]
    for sim, column in (("mujoco", "mj"), ("single_track", "st")):
        args += ["--curve", "run A", sim, str(t), column]
    done = subprocess.run(args, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
