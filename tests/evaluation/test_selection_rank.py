"""experiments/selection_rank.py: rank agreement against hand-computed values, and the script
run on two small CSVs in a subprocess."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "experiments" / "selection_rank.py"


@pytest.fixture
def load(experiment_script):
    return lambda: experiment_script("selection_rank")


def test_rank_agreement_matches_the_hand_computed_coefficients(load):
    a = load().rank_agreement([1.0, 2.0, 3.0, 4.0], [1.0, 3.0, 2.0, 4.0])
    # one swapped neighbour pair: sum d^2 = 2, rho = 1 - 6 * 2 / (4 * 15) = 0.8;
    # 5 concordant and 1 discordant pair of 6: tau = 4 / 6
    assert a["spearman"] == pytest.approx(0.8)
    assert a["kendall"] == pytest.approx(4 / 6)
    assert load().rank_agreement([1, 2, 3], [3, 2, 1])["spearman"] == pytest.approx(-1.0)
    with pytest.raises(ValueError, match=">= 3 snapshots"):
        load().rank_agreement([1, 2], [1, 2])


def test_rank_of_shares_a_tie_at_its_best_rank(load):
    rank_of = load().rank_of
    scores = {10: 0.5, 20: 0.9, 30: 0.5, 40: 0.1}
    assert [rank_of(s, scores) for s in (20, 10, 30, 40)] == [1, 2, 2, 4]


def test_the_script_joins_the_files_on_step(tmp_path):
    (tmp_path / "sel.csv").write_text(
        "snapshot,step,mean_progress\na,100,0.2\nb,200,0.9\nc,300,0.5\nd,400,0.7\n"
    )
    (tmp_path / "curve.csv").write_text(
        "step,clean_circuits,mean_progress\n100,1,0.1\n200,9,0.8\n300,4,0.5\n500,20,1.0\n"
    )
    done = subprocess.run([sys.executable, str(SCRIPT), "sel.csv", "curve.csv"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "3 snapshots in both (100 to 300 env steps)" in done.stdout
    assert "+1.000" in done.stdout  # 100 < 300 < 200 on both sides
    assert "selection's pick: 200 (9 circuits clean, rank 1 of 3" in done.stdout
    bad = tmp_path / "bad.csv"
    bad.write_text("step,progress\n1,0.5\n")
    done = subprocess.run([sys.executable, str(SCRIPT), "bad.csv", "curve.csv"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode != 0 and "bad.csv: needs columns step, mean_progress" in done.stderr
