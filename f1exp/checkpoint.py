"""Checkpoints: written atomically, read with errors that say what is wrong and where.

A checkpoint holds everything a run needs to continue honestly: model and optimiser state,
counters, the replay buffer, RNG states, and the composed config it was trained with.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

FORMAT = "f1exp-checkpoint-v1"
REQUIRED = ("format", "config", "agent", "counters")


class CheckpointError(RuntimeError):
    pass


def save_checkpoint(path: Path, payload: dict[str, Any]) -> None:
    """torch.save to a temporary file in the same folder, fsync, then rename over `path`:
    a crash (or SIGKILL) mid-write leaves the previous checkpoint intact."""
    import torch

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    with open(tmp, "wb") as f:
        torch.save({"format": FORMAT, **payload}, f)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def load_checkpoint(path: Path, map_location: str = "cpu") -> dict[str, Any]:
    import torch

    path = Path(path)
    if path.is_dir():
        path = path / "checkpoint.pt"
    if not path.exists():
        raise CheckpointError(f"checkpoint not found: {path}")
    try:
        payload = torch.load(path, map_location=map_location, weights_only=False)
    except Exception as e:  # truncated zip, not a torch file, ...
        raise CheckpointError(f"checkpoint {path} is corrupt or not a checkpoint: {e}") from e
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise CheckpointError(f"{path} is not an f1exp checkpoint (expected format {FORMAT})")
    missing = [k for k in REQUIRED if k not in payload]
    if missing:
        raise CheckpointError(f"checkpoint {path} lacks {missing}")
    return payload


def check_compatible(saved_cfg, cfg, path: Path, keys) -> None:
    """Refuse a checkpoint whose config differs from `cfg` at any of `keys` (e.g. env.lidar)."""
    from omegaconf import OmegaConf

    def plain(node):
        if OmegaConf.is_config(node):
            return OmegaConf.to_container(node, resolve=True)
        return node

    for key in keys:
        a = plain(OmegaConf.select(saved_cfg, key))
        b = plain(OmegaConf.select(cfg, key))
        if a != b:
            raise CheckpointError(
                f"checkpoint {path} was trained with {key}={a}, but the config has {key}={b}"
            )
