"""experiments/select_speed_factor.py: the factor whose worse simulator laps the most held-out
circuits clean, the faster one on a tie."""

import pytest


@pytest.fixture
def script(experiment_script):
    return experiment_script("select_speed_factor")


def rows(table):
    return [{"sim": sim, "speed_factor": f, "clean": c} for sim, f, c in table]


def test_the_worse_simulator_decides(script):
    table = [("mujoco", 1.0, 12), ("single_track", 1.0, 29),  # worse: 12
             ("mujoco", 0.9, 20), ("single_track", 0.9, 22),  # worse: 20
             ("mujoco", 0.8, 25), ("single_track", 0.8, 18)]  # worse: 18  # fmt: skip
    assert script.choose(rows(table)) == 0.9


def test_a_tie_goes_to_the_faster_factor(script):
    table = [("mujoco", 1.0, 20), ("single_track", 1.0, 25),
             ("mujoco", 0.85, 25), ("single_track", 0.85, 20)]  # fmt: skip
    assert script.choose(rows(table)) == 1.0
    assert script.choose(rows([("mujoco", 0.8, 3), ("mujoco", 0.9, 3)])) == 0.9
