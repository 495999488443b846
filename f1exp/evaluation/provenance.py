"""What an evaluation record says about itself: which driver, which checkpoint (path and
sha256), which track and simulator, the full config used, the f1exp version and git commit."""

from __future__ import annotations

import hashlib
import subprocess
from importlib import metadata
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from f1exp.checkpoint import saved_config
from f1exp.config import REPO_ROOT

# The parts of the config a checkpoint brings with it: overriding them cannot change its agent.
CHECKPOINT_NODES = ("agent", "model", "encoder")


def ignored_with_checkpoint(overrides: list[str]) -> list[str]:
    """Command-line overrides that a checkpoint's own agent would silently ignore."""
    out = []
    for override in overrides:
        key = override.partition("=")[0].lstrip("+~").split("@")[0]
        top = key.replace("/", ".").split(".")[0]
        if top in CHECKPOINT_NODES and key not in ("agent",) and not key.startswith("agent.policy"):
            out.append(override)
    return out


def refuse_ignored_overrides(cfg) -> None:
    """A learned agent evaluated from a checkpoint: refuse command-line overrides of the agent,
    model or encoder, which the checkpoint's own config would silently replace."""
    from hydra.core.hydra_config import HydraConfig

    if cfg.agent.get("learner") is None or cfg.checkpoint is None or not HydraConfig.initialized():
        return
    ignored = ignored_with_checkpoint(list(HydraConfig.get().overrides.task))
    if ignored:
        raise ValueError(
            f"{ignored}: the checkpoint brings its own agent, model and encoder, so these "
            "overrides would be ignored; drop them (train a new agent to change them)"
        )


def sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def git_commit() -> str | None:
    if not (REPO_ROOT / ".git").exists():
        return None
    try:
        out = subprocess.run(
            ["git", "-C", str(REPO_ROOT), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=10,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() or None if out.returncode == 0 else None


def provenance(cfg: DictConfig, sim_choice: str | None, track_name: str, device: str) -> dict:
    """The record's header; with a checkpoint, the config it holds is the one of its agent."""
    config = OmegaConf.to_container(cfg, resolve=True)
    checkpoint = None
    if cfg.agent.get("learner") is not None and cfg.checkpoint is not None:
        path = Path(cfg.checkpoint).resolve()
        checkpoint = {"path": str(path), "sha256": sha256(path)}
        saved = saved_config(path)
        driving = config["agent"].get("policy")  # how it drove here (agent.policy.* overrides)
        for node in CHECKPOINT_NODES:
            config[node] = saved.get(node)
        if isinstance(config["agent"], dict):
            config["agent"]["policy"] = driving
    try:
        version = metadata.version("f1exp")
    except metadata.PackageNotFoundError:
        version = None
    return {
        "agent": cfg.agent.name,
        "checkpoint": checkpoint,
        "track": track_name,
        "sim": sim_choice or cfg.sim.get("_target_"),
        "device": device,
        "f1exp_version": version,
        "git_commit": git_commit(),
        "config": config,
    }
