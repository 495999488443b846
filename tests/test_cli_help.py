"""--help describes each entry point and lists the presets, read from experiments/ and sweeps/."""

import subprocess
import sys

import pytest

from f1exp.config import CONFIG_ROOT

ABOUT = [("f1exp.train", "train an agent to race"), ("f1exp.evaluate", "evaluation episodes")]


@pytest.mark.integration  # a CLI subprocess each
@pytest.mark.parametrize(("entry", "words"), ABOUT)
def test_help_describes_the_app_and_lists_every_preset(entry, words):
    done = subprocess.run([sys.executable, "-m", entry, "--help"], capture_output=True,
                          text=True, timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stderr[-2000:]
    assert words in done.stdout.splitlines()[0]
    for group in ("experiments", "sweeps"):
        for preset in (CONFIG_ROOT / group).glob("*.yaml"):
            line = next(x for x in done.stdout.splitlines() if f"{group}={preset.stem} " in x)
            assert len(line.split()) > 2, f"{preset} has no description line"
    assert "hydra/launcher=joblib | submitit_local | submitit_slurm | ray" in done.stdout
