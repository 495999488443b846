"""The wheel works outside the checkout: built, installed into a fresh venv, and run from a
folder that is not the repository."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

tomllib = pytest.importorskip("tomllib")  # Python 3.11+
REPO = Path(__file__).resolve().parents[1]
UV = shutil.which("uv")


def test_every_preset_ships_in_the_wheel():
    table = tomllib.loads((REPO / "pyproject.toml").read_text())
    shipped = table["tool"]["hatch"]["build"]["targets"]["wheel"]["force-include"]
    presets = {p.relative_to(REPO).as_posix() for p in (REPO / "experiments").glob("*.yaml")}
    presets.add("experiments/agents")  # each agent's sizes in a preset (experiments/agents/)
    assert presets <= set(shipped), f"add to force-include: {presets - set(shipped)}"
    assert {"conf", "sweeps"} <= set(shipped)


@pytest.mark.integration
@pytest.mark.skipif(UV is None, reason="uv is not on PATH (it builds the wheel and the venv)")
def test_installed_wheel_evaluates_from_outside_the_checkout(tmp_path):
    def run(*cmd, cwd=tmp_path):
        done = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, f"{cmd}: {done.stderr[-3000:]}"
        return done

    run(UV, "build", "--wheel", "--out-dir", str(tmp_path / "dist"), cwd=REPO)
    wheel = next((tmp_path / "dist").glob("f1exp-*.whl"))
    venv = tmp_path / "venv"
    run(UV, "venv", "--quiet", "--python", sys.executable, str(venv))
    python = venv / "bin" / "python"
    run(UV, "pip", "install", "--quiet", "--python", str(python), str(wheel))
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    where = run(str(python), "-c", "import f1exp.config as c; print(c.CONF_DIR)", cwd=outside)
    assert str(venv) in where.stdout and REPO.as_posix() not in where.stdout
    run(str(venv / "bin" / "f1exp-eval"), "agent=ftg", "track=oval", "sim=single_track",
        "eval.episodes=1", "eval.laps=1", "eval.render_png=false",
        "hydra.run.dir=run", cwd=outside)  # fmt: skip
    results = json.loads((outside / "run" / "results.json").read_text())
    assert results["summary"]["total_laps"] == 1 and results["summary"]["collision_rate"] == 0
    assert results["provenance"]["git_commit"] is None  # not a checkout
    run(str(python), "-c", "import f1exp; f1exp.make_env('experiments=smoke').reset(seed=0)",
        cwd=outside)  # fmt: skip
    # the launcher plugins sit in Hydra's namespace, where Hydra looks for them
    plugin = run(str(python), "-c", "import hydra_plugins.f1exp_launchers.requeue as r; "
                 "print(r.__file__)", cwd=outside)  # fmt: skip
    assert str(venv) in plugin.stdout
    sweep = run(str(venv / "bin" / "f1exp-eval"), "-m", "hydra/launcher=submitit_local",
                "agent=ftg", "track=oval", "sim=single_track", "eval.episodes=1",
                "eval.laps=1", "eval.render_png=false", "seed=0,1", "hydra.sweep.dir=sweep",
                cwd=outside)  # fmt: skip
    assert "2 of 2 jobs completed" in sweep.stderr + sweep.stdout
