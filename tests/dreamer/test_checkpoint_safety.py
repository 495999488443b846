"""Opening a checkpoint never runs code from it."""

import os
import subprocess
import sys

import pytest
import torch

from f1exp.checkpoint import FORMAT, CheckpointError, load_checkpoint, save_checkpoint


class Payload:
    """What an attacker puts in a .pt file: unpickling it runs a shell command."""

    def __init__(self, marker):
        self.marker = marker

    def __reduce__(self):
        return (os.system, (f"touch {self.marker}",))


def test_a_malicious_checkpoint_is_refused_without_running(tmp_path):
    marker = tmp_path / "pwned"
    path = tmp_path / "evil.pt"
    torch.save({"format": FORMAT, "config": {}, "agent": Payload(marker), "counters": {}}, path)
    with pytest.raises(CheckpointError, match="weights-only"):
        load_checkpoint(path)
    assert not marker.exists()
    # The file is live: a trusting torch.load would have run it (checked in a subprocess).
    code = f"import torch; torch.load({str(path)!r}, weights_only=False)"
    subprocess.run([sys.executable, "-c", code], cwd=tmp_path, check=False, capture_output=True)
    assert marker.exists()


def test_an_old_pickled_checkpoint_is_refused_with_the_conversion(tmp_path):
    import numpy as np

    old = tmp_path / "old.pt"
    payload = {"format": FORMAT, "config": {}, "agent": {}, "counters": {}}
    torch.save({**payload, "replay": {"data": {"reward": np.zeros((2, 3), np.float32)}}}, old)
    with pytest.raises(CheckpointError, match="--convert-trusted"):
        load_checkpoint(old)
    new = tmp_path / "new.pt"
    subprocess.run(
        [sys.executable, "-m", "f1exp.dreamer.checkpoint", "--convert-trusted", old, new],
        check=True,
        capture_output=True,
    )
    converted = load_checkpoint(new)
    assert torch.equal(converted["replay"]["data"]["reward"], torch.zeros(2, 3))


def test_a_saved_checkpoint_reads_back_weights_only(tmp_path):
    state = {"w": torch.arange(3.0)}
    save_checkpoint(tmp_path / "c.pt", {"config": {"a": [1, 2.5, None]}, "agent": state,
                                        "counters": {"step": 4}})  # fmt: skip
    back = load_checkpoint(tmp_path / "c.pt")
    assert back["counters"] == {"step": 4} and torch.equal(back["agent"]["w"], state["w"])


def test_an_interrupted_save_keeps_the_old_checkpoint_and_leaves_no_half_file(
    tmp_path, monkeypatch
):
    path = tmp_path / "checkpoint.pt"
    save_checkpoint(path, {"config": {"step": 1}, "agent": {}, "counters": {}})

    def interrupted(obj, f):  # a second Ctrl-C arriving mid-write
        f.write(b"PK\x03\x04 half a zip")
        raise KeyboardInterrupt

    monkeypatch.setattr(torch, "save", interrupted)
    with pytest.raises(KeyboardInterrupt):
        save_checkpoint(path, {"config": {"step": 2}, "agent": {}, "counters": {}})
    monkeypatch.undo()
    assert load_checkpoint(path)["config"] == {"step": 1}
    assert [p.name for p in tmp_path.iterdir()] == ["checkpoint.pt"]
