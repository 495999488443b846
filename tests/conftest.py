import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SHARED_TRACKS = REPO.parent / "shared" / "tracks" / "f1tenth_racetracks"

# Tests run many small torch ops side by side with env code: one thread keeps them predictable.
os.environ.setdefault("OMP_NUM_THREADS", "1")


@pytest.fixture(scope="session")
def real_tracks() -> Path:
    if not SHARED_TRACKS.is_dir():
        pytest.skip(
            f"real circuits not available: {SHARED_TRACKS} is absent (GPL data, not in repo)"
        )
    return SHARED_TRACKS
