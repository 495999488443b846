import os
import subprocess
import tempfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SHARED_TRACKS = REPO.parent / "shared" / "tracks" / "f1tenth_racetracks"

# Tests run many small torch ops side by side with env code: one thread keeps them predictable.
os.environ.setdefault("OMP_NUM_THREADS", "1")
# Hypothesis keeps a cache in ./.hypothesis (the checkout) unless told otherwise.
os.environ.setdefault(
    "HYPOTHESIS_STORAGE_DIRECTORY", str(Path(tempfile.gettempdir()) / "f1exp-hypothesis")
)


@pytest.fixture(scope="session")
def experiment_script():
    """A loader of experiments/NAME.py as a module (the scripts are no package): call it with
    NAME; its `.path` is the file, for running the script in a subprocess."""
    import importlib.util

    def load(name: str):
        path = REPO / "experiments" / f"{name}.py"
        spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        module.path = path
        return module

    return load


@pytest.fixture(scope="session")
def real_tracks() -> Path:
    if not SHARED_TRACKS.is_dir():
        pytest.skip(
            f"real circuits not available: {SHARED_TRACKS} is absent (GPL data, not in repo)"
        )
    return SHARED_TRACKS


# Ignored folders the tools themselves keep; any other new one (outputs/, multirun/, runs/: a
# Hydra run without hydra.run.dir) is a test writing into the checkout.
TOOL_CACHES = {"__pycache__", ".pytest_cache", ".ruff_cache", ".venv"}


def checkout_entries() -> set[str]:
    """git status lines of the checkout: changed and untracked files, and ignored folders other
    than the tools' caches. Empty outside a git checkout."""

    def status(*args):
        cmd = ["git", "-C", str(REPO), "status", "--porcelain", *args]
        done = subprocess.run(cmd, capture_output=True, text=True)
        return done.stdout.splitlines() if done.returncode == 0 else []

    lines = set(status("--untracked-files=all"))
    for line in status("--ignored", "--untracked-files=normal"):
        if line.startswith("!! ") and not TOOL_CACHES & set(Path(line[3:]).parts):
            lines.add(line)
    return lines


@pytest.fixture(scope="session", autouse=True)
def checkout_stays_clean():
    """Tests write into tmp paths only: a file they leave in the checkout fails the session."""
    before = checkout_entries()
    yield
    new = sorted(checkout_entries() - before)
    assert not new, (
        "the tests left these in the checkout (give them a tmp path; an edit made elsewhere "
        "during the run shows here too):\n" + "\n".join(new)
    )
