"""The observation contract a checkpoint carries: read it, and refuse to drive its weights under
another (f1exp.checkpoint is the file format; this is what the file says of observations)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from f1exp.checkpoint import CheckpointError, peek_checkpoint
from f1exp.sensors.observation import ObservationContract


def checkpoint_contract(payload: dict[str, Any], path: Path) -> ObservationContract:
    """The observation contract a checkpoint's policy was trained under: its `contract` entry
    (f1exp.training.checkpoint writes it), or for a checkpoint saved before it had one, the
    same settings read from the env node of the config it carries."""
    try:
        if "contract" in payload:
            return ObservationContract.from_dict(payload["contract"], where="contract")
        return ObservationContract.from_dict(payload["config"]["env"], where="config.env")
    except (KeyError, ValueError, TypeError) as e:
        raise CheckpointError(f"checkpoint {path}: its observation contract: {e}") from e


def saved_contract(path: Path) -> ObservationContract:
    """`checkpoint_contract` of the file at `path`, read without loading its tensors."""
    return checkpoint_contract(peek_checkpoint(path), path)


def check_contract(saved: ObservationContract, contract: ObservationContract, path: Path) -> None:
    """Refuse to run a checkpoint's policy under another observation contract than its own
    (its weights read those observations and act on those actions), naming every key."""
    diffs = saved.differences(contract)
    if diffs:
        trained = ", ".join(f"env.{k}={a}" for k, a, _ in diffs)
        given = ", ".join(f"env.{k}={b}" for k, _, b in diffs)
        raise CheckpointError(
            f"checkpoint {path} was trained with {trained}, but the config has {given}"
        )
