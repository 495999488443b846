"""The trainer's checkpoint: the agent, the replay, the counters and the RNG states, with the
config the run trains with and its observation contract (`contract`: what the weights read and
act on, f1exp.sensors.observation), in one file written atomically (f1exp.dreamer.checkpoint)."""

from __future__ import annotations

import random
from dataclasses import asdict, dataclass
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from f1exp.dreamer.checkpoint import (
    CheckpointError,
    check_contract,
    checkpoint_contract,
    load_checkpoint,
    save_checkpoint,
)
from f1exp.sensors.observation import ObservationContract


@dataclass
class Counters:
    step: int = 0  # env steps over all envs
    updates: int = 0
    episodes: int = 0
    seconds: float = 0.0  # wall-clock time spent training, over every session of the run


def save_run(path: Path, cfg: DictConfig, agent, replay, ratio, counters: Counters) -> None:
    import torch

    save_checkpoint(
        path,
        {
            "config": OmegaConf.to_container(cfg, resolve=True),
            "contract": ObservationContract.from_env(cfg.env).to_dict(),
            "agent": agent.state_dict(),
            "replay": replay.state_dict(),
            "counters": {**asdict(counters), "ratio": ratio.state_dict()},
            "rng": {"python": random.getstate(), "torch": torch.get_rng_state()},
        },
    )


def save_best(path: Path, cfg: DictConfig, agent, counters: Counters, evaluation: dict) -> None:
    """The weights of the best evaluation so far (no replay, no optimiser state: a policy to
    race, not a run to continue), loadable by f1exp-eval and f1exp-drive like checkpoint.pt."""
    save_checkpoint(
        path,
        {
            "config": OmegaConf.to_container(cfg, resolve=True),
            "contract": ObservationContract.from_env(cfg.env).to_dict(),
            "agent": agent.state_dict(with_optimizer=False),
            "counters": asdict(counters),
            "evaluation": {k: v for k, v in evaluation.items() if v is not None},
        },
    )


def load_run(run_dir: Path) -> dict:
    """The payload of run_dir/checkpoint.pt (errors name the file)."""
    return load_checkpoint(Path(run_dir) / "checkpoint.pt")


def restore_run(payload: dict, agent, replay, ratio) -> Counters:
    """Put the saved state back into the freshly built agent, replay and ratio."""
    import torch

    agent.load_state_dict(payload["agent"])
    replay.load_state_dict(payload["replay"])
    saved = payload["counters"]
    ratio.load_state_dict(saved["ratio"])
    random.setstate(payload["rng"]["python"])
    torch.set_rng_state(payload["rng"]["torch"])
    return Counters(
        **{k: saved[k] for k in ("step", "updates", "episodes")},
        seconds=float(saved.get("seconds", 0.0)),  # older checkpoints did not count it
    )


def init_weights(path: Path, cfg: DictConfig, agent) -> dict:
    """Start a new run from the weights of `path` (init_from=CHECKPOINT: fine-tuning, or a run
    whose replay was lost): the modules are loaded; the optimiser, the update counter and the
    replay start fresh. Refused, naming the key, when the checkpoint was trained on other
    observations or actions. Returns what the run records of its origin."""
    payload = load_checkpoint(Path(path))
    saved = checkpoint_contract(payload, Path(path))
    check_contract(saved, ObservationContract.from_env(cfg.env), Path(path))
    weights = {k: v for k, v in payload["agent"].items() if k != "optimizer"}
    weights.update(updates=0, nonfinite_skips=0)  # a new run counts its own updates
    try:
        agent.load_state_dict(weights)
    except (RuntimeError, KeyError) as e:  # another model size or encoder
        raise CheckpointError(
            f"init_from={path}: its weights do not fit this agent (was it trained with other "
            f"model= / encoder= settings?): {e}"
        ) from e
    counters = payload.get("counters", {})
    return {
        "path": str(Path(path).resolve()),
        "env_steps": int(counters.get("step", 0)),
        "updates": int(counters.get("updates", 0)),
    }
