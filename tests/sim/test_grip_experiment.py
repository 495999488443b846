"""experiments/grip.py: the lateral acceleration of a driven path against a circle's v^2 / R,
and its steady-cornering table in a subprocess."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest


def test_a_circle_driven_at_constant_speed_gives_v_squared_over_r(experiment_script):
    grip = experiment_script("grip")
    radius, speed, dt = 4.0, 6.0, 0.04
    angle = np.arange(200) * speed * dt / radius
    xy = radius * np.column_stack([np.cos(angle), np.sin(angle)])
    ay = grip.path_lateral_acceleration(xy, np.full(200, speed), smooth=5)
    # the moving average runs off the ends over its half width
    assert ay[3:-3] == pytest.approx(speed**2 / radius, rel=1e-3)
    assert grip.circle_radius(xy[:40]) == pytest.approx(radius, rel=1e-9)
    straight = np.column_stack([np.arange(50) * 0.2, np.zeros(50)])
    assert np.all(grip.path_lateral_acceleration(straight, np.full(50, 5.0), 5) == 0.0)


@pytest.mark.integration  # the script in a subprocess, driving both simulators
def test_steady_cornering_table_bounds_saturating_tyres_by_mu_g(tmp_path, experiment_script):
    out = tmp_path / "grip.txt"
    args = ["--speeds", "7", "--steers", "0.3", "--hold", "2", "--fit", "0.8", "--out", str(out)]
    script = experiment_script("grip").path
    subprocess.run([sys.executable, str(script), *args], check=True, capture_output=True)
    lines = [row for row in out.read_text().splitlines() if row.startswith(("mujoco", "single"))]
    rows = {row.split("  ")[0].strip(): float(row.split()[-1]) for row in lines}
    assert set(rows) == {"mujoco", "single_track tyres=linear", "single_track tyres=saturating"}
    mu_g = 1.0489 * 9.81  # conf/vehicle/f1tenth.yaml's mu (f1tenth_gym)
    assert rows["single_track tyres=saturating"] <= mu_g < rows["single_track tyres=linear"]
