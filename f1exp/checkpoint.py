"""Checkpoint files, for every learner: written atomically, read with errors that say what is
wrong and where.

A checkpoint holds the learner's state (its networks, optimisers, and in a run's checkpoint.pt
its replay) and the composed config it was trained with; the trainer adds what its run needs to
continue (f1exp.training.checkpoint). Everything in
it is a tensor or a plain value (numbers, strings, lists, dicts), so it is read weights-only:
opening someone else's file never runs code from it. Configs saved by older versions are brought
up to date on reading (`upgrade_config`); files of versions that pickled numpy arrays are
refused with the command that converts one you trust:

    uv run python -m f1exp.checkpoint --convert-trusted OLD.pt NEW.pt

To ship a trained agent, keep its weights and config and drop the rest (replay, optimiser
state, RNG states): the file f1exp-eval and f1exp-drive load, a few MB instead of tens:

    uv run python -m f1exp.checkpoint --weights-only RUN/checkpoint.pt agent.pt
"""

from __future__ import annotations

import argparse
import os
import pickle
import re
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
    try:
        with open(tmp, "wb") as f:
            torch.save({"format": FORMAT, **payload}, f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:  # an interrupted write (a second Ctrl-C) leaves no half file behind
        tmp.unlink(missing_ok=True)
        raise


def load_checkpoint(path: Path, map_location: str = "cpu") -> dict[str, Any]:
    import torch

    path = Path(path)
    if path.is_dir():
        path = path / "checkpoint.pt"
    if not path.exists():
        raise CheckpointError(f"checkpoint not found: {path}")
    try:
        payload = torch.load(path, map_location=map_location, weights_only=True)
    except pickle.UnpicklingError as e:  # an object other than tensors and plain values
        found = re.search(r"GLOBAL (\S+)", str(e))
        raise CheckpointError(
            f"checkpoint {path} holds objects that a weights-only read refuses "
            f"({found.group(1) if found else 'not a tensor or plain value'}); "
            "if it is an f1exp checkpoint from before "
            "weights-only reading and you trust it, convert it: uv run python -m "
            f"f1exp.checkpoint --convert-trusted {path} NEW.pt"
        ) from e
    except Exception as e:  # truncated zip, not a torch file, ...
        raise CheckpointError(f"checkpoint {path} is corrupt or not a checkpoint: {e}") from e
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise CheckpointError(f"{path} is not an f1exp checkpoint (expected format {FORMAT})")
    missing = [k for k in REQUIRED if k not in payload]
    if missing:
        raise CheckpointError(f"checkpoint {path} lacks {missing}")
    payload["config"] = upgrade_config(payload["config"])
    return payload


# Settings of DreamerV3's agent added after its checkpoints existed, with the value that
# reproduces how the old runs trained (the key was absent, so the code of the day did this).
ADDED_SETTINGS = {
    "agent.actor_input_grad": True,
    "agent.compile_after": 0,  # agent.compile used to compile from the first update
    "agent.compile_mlps": False,
    "agent.compute_world_model": False,  # the world model's update ran in float32
    "agent.rssm.batched_weight_grad": True,  # the same maths either way
    "agent.imag_action_clip": False,  # imagined actions were fed to the model unclipped
    "agent.actor_ema": {"rate": 0.0},  # no averaged actor was kept
    "agent.policy.speed_factor": 1.0,  # evaluations drove at the actor's own speeds
}
# Encoder nodes saved with a `name` (before encoders were chosen by `_target_`).
LEGACY_ENCODERS = {
    "mlp": "f1exp.dreamer.encoders.MLPEncoder",
    "cnn_polar": "f1exp.dreamer.lidar_encoders.PolarCNNEncoder",
    "cnn_bev": "f1exp.dreamer.lidar_encoders.BirdsEyeCNNEncoder",
    "conv1d": "f1exp.dreamer.lidar_encoders.ScanConv1dEncoder",
}
LEGACY_DECODERS = {
    "scan": {"_target_": "f1exp.dreamer.decoders.MLPDecoder", "_partial_": True},
    "image": {"_target_": "f1exp.dreamer.lidar_decoders.LidarImageDecoder", "_partial_": True},
}
# The learner of configs saved before agent.learner existed, and learner targets since renamed
# (agent.learner named DreamerV3's agent before it named the learner protocol's adapter).
LEARNER = {"_target_": "f1exp.dreamer.learner.DreamerLearner", "_partial_": True}
RENAMED_LEARNERS = {"f1exp.dreamer.agent.DreamerAgent": LEARNER["_target_"]}


def upgrade_config(config: dict[str, Any]) -> dict[str, Any]:
    """A saved config (plain dict) in today's shape: the settings it predates filled in as the
    old code behaved, its encoder and learner named by `_target_`."""
    from omegaconf import OmegaConf

    cfg = OmegaConf.create(config)
    agent, encoder = cfg.get("agent"), cfg.get("encoder")
    if agent is not None and "learner" not in agent:
        agent.learner = LEARNER
    elif agent is not None and agent.learner.get("_target_") in RENAMED_LEARNERS:
        agent.learner._target_ = RENAMED_LEARNERS[agent.learner._target_]
    if agent is not None and agent.learner.get("_target_") == LEARNER["_target_"]:
        for key, value in ADDED_SETTINGS.items():  # DreamerV3's settings, not another learner's
            parent = key.rsplit(".", 1)[0]
            if OmegaConf.select(cfg, parent) is not None and OmegaConf.select(cfg, key) is None:
                OmegaConf.update(cfg, key, value)
    if encoder is not None and "_target_" not in encoder and "name" in encoder:
        name = encoder.pop("name")
        if name not in LEGACY_ENCODERS:
            raise CheckpointError(f"saved config names an unknown encoder {name!r}")
        encoder["_target_"], encoder["_partial_"] = LEGACY_ENCODERS[name], True
        old = encoder.pop("decoder", None) or {"target": "scan"}
        decoder = dict(LEGACY_DECODERS[old["target"]])
        if old["target"] == "image":
            decoder["image_loss"] = old["image_loss"]
        encoder["decoder"] = decoder
    return OmegaConf.to_container(cfg)


def peek_checkpoint(path: Path) -> dict[str, Any]:
    """The payload memory-mapped: its plain entries without reading its tensors into memory."""
    import torch

    path = Path(path)
    if path.is_dir():
        path = path / "checkpoint.pt"
    if not path.exists():
        raise CheckpointError(f"checkpoint not found: {path}")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True, mmap=True)
    except Exception as e:  # noqa: BLE001 - load_checkpoint names the problem in detail
        raise CheckpointError(f"checkpoint {path}: cannot read its config: {e}") from e
    if not isinstance(payload, dict) or "config" not in payload:
        raise CheckpointError(f"{path} is not an f1exp checkpoint (expected format {FORMAT})")
    return payload


def saved_config(path: Path) -> dict[str, Any]:
    """The (upgraded) config a checkpoint was trained with, read without loading its tensors
    into memory (memory-mapped)."""
    return upgrade_config(peek_checkpoint(path)["config"])


def _tensors_for_arrays(obj):
    import numpy as np
    import torch

    if isinstance(obj, np.ndarray):
        return torch.from_numpy(obj.copy())
    if isinstance(obj, dict):
        return {k: _tensors_for_arrays(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return type(obj)(_tensors_for_arrays(v) for v in obj)
    return obj


def convert_trusted(src: Path, dst: Path) -> None:
    """Rewrite an old checkpoint (numpy arrays pickled) as one that reads weights-only. This
    unpickles `src` fully, which can run code from it: only for files you trust."""
    import torch

    payload = torch.load(src, map_location="cpu", weights_only=False)
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise CheckpointError(f"{src} is not an f1exp checkpoint (expected format {FORMAT})")
    save_checkpoint(dst, {k: v for k, v in _tensors_for_arrays(payload).items() if k != "format"})


def export_weights(src: Path, dst: Path) -> None:
    """Write the agent's weights, the config and the counters of `src` (a run's checkpoint.pt
    or best.pt) to `dst`: what a driver needs, nothing a continued run would."""
    payload = load_checkpoint(src)
    agent = {k: v for k, v in payload["agent"].items() if k != "optimizer"}
    keep = {k: payload[k] for k in ("config", "contract", "counters", "evaluation") if k in payload}
    save_checkpoint(dst, {**keep, "agent": agent})


def main() -> None:
    ap = argparse.ArgumentParser(description="Convert or slim down an f1exp checkpoint.")
    task = ap.add_mutually_exclusive_group(required=True)
    task.add_argument("--convert-trusted", nargs=2, metavar=("OLD", "NEW"), type=Path)
    task.add_argument("--weights-only", nargs=2, metavar=("CHECKPOINT", "OUT"), type=Path)
    args = ap.parse_args()
    if args.convert_trusted:
        convert_trusted(*args.convert_trusted)
        dst = args.convert_trusted[1]
    else:
        export_weights(*args.weights_only)
        dst = args.weights_only[1]
    load_checkpoint(dst)  # reads back, weights-only
    print(f"wrote {dst} ({dst.stat().st_size / 1e6:.1f} MB)")


if __name__ == "__main__":
    main()
