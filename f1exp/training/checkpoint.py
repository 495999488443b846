"""The trainer's checkpoint: the learner's state ("agent": networks, optimisers; "replay": its
replay or rollout and its schedule), the counters and the RNG states, with the config the run
trains with and its observation contract (`contract`: what the weights read and act on,
f1exp.sensors.observation), in one file written atomically (f1exp/checkpoint.py). Any learner of
the learner protocol (f1exp/learners/protocol.py)."""

from __future__ import annotations

import random
from dataclasses import asdict, dataclass
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from f1exp.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from f1exp.sensors.observation import ObservationContract
from f1exp.sensors.saved_contract import check_contract, checkpoint_contract


@dataclass
class Counters:
    step: int = 0  # env steps over all envs
    updates: int = 0
    episodes: int = 0
    seconds: float = 0.0  # wall-clock time spent training, over every session of the run


def save_run(path: Path, cfg: DictConfig, learner, counters: Counters) -> None:
    import torch

    save_checkpoint(
        path,
        {
            "config": OmegaConf.to_container(cfg, resolve=True),
            "contract": ObservationContract.from_env(cfg.env).to_dict(),
            "agent": learner.state_dict(),
            "replay": learner.run_state(),
            "counters": asdict(counters),
            "rng": {"python": random.getstate(), "torch": torch.get_rng_state()},
        },
    )


def save_best(path: Path, cfg: DictConfig, learner, counters: Counters, evaluation: dict) -> None:
    """The weights of the best evaluation so far (no replay, no optimiser state: a policy to
    race, not a run to continue), loadable by f1exp-eval and f1exp-drive like checkpoint.pt."""
    save_checkpoint(
        path,
        {
            "config": OmegaConf.to_container(cfg, resolve=True),
            "contract": ObservationContract.from_env(cfg.env).to_dict(),
            "agent": learner.state_dict(with_optimizer=False),
            "counters": asdict(counters),
            "evaluation": {k: v for k, v in evaluation.items() if v is not None},
        },
    )


def load_run(run_dir: Path) -> dict:
    """The payload of run_dir/checkpoint.pt (errors name the file)."""
    return load_checkpoint(Path(run_dir) / "checkpoint.pt")


def restore_run(payload: dict, learner) -> Counters:
    """Put the saved state back into the freshly built learner."""
    import torch

    learner.load_state_dict(payload["agent"])
    saved = payload["counters"]
    run_state = payload["replay"]
    if "ratio" in saved:  # before the learner protocol: DreamerV3's ratio among the counters
        run_state = {"replay": run_state, "ratio": saved["ratio"]}
    learner.load_run_state(run_state)
    random.setstate(payload["rng"]["python"])
    torch.set_rng_state(payload["rng"]["torch"])
    return Counters(
        **{k: saved[k] for k in ("step", "updates", "episodes")},
        seconds=float(saved.get("seconds", 0.0)),  # older checkpoints did not count it
    )


def init_weights(path: Path, cfg: DictConfig, learner) -> dict:
    """Start a new run from the weights of `path` (init_from=CHECKPOINT: fine-tuning, or a run
    whose replay was lost): the modules are loaded; the optimiser (unless init_optimizer), the
    replay (unless init_replay) and the update counter start fresh. Refused, naming the key,
    when the checkpoint was trained on other observations or actions. Returns what the run
    records of its origin."""
    payload = load_checkpoint(Path(path))
    check_contract(
        checkpoint_contract(payload, Path(path)), ObservationContract.from_env(cfg.env), Path(path)
    )
    saved = OmegaConf.create(payload["config"])
    ours, theirs = cfg.agent.learner.get("_target_"), saved.agent.learner.get("_target_")
    if ours != theirs:
        raise CheckpointError(
            f"init_from={path}: its weights are agent={saved.agent.get('name')} "
            f"({theirs}), this run trains agent={cfg.agent.get('name')} ({ours})"
        )
    try:
        learner.load_weights(payload["agent"])
    except (RuntimeError, KeyError) as e:  # another model size or encoder
        raise CheckpointError(
            f"init_from={path}: its weights do not fit this agent (was it trained with other "
            f"model= / encoder= settings?): {e}"
        ) from e
    # what a full checkpoint.pt holds beside the weights, taken on request
    extras = (
        ("init_optimizer", "load_optimizer", payload["agent"].get("optimizer"),
         "optimiser state", "weights alone (no optimiser state)"),
        ("init_replay", "load_replay", payload.get("replay"), "replay", "no replay"),
    )  # fmt: skip
    for key, method, state, what, absent in extras:
        if not cfg.get(key):
            continue
        if not hasattr(learner, method):
            raise CheckpointError(
                f"{key}=true: agent={cfg.agent.get('name')} cannot take another run's {what}"
            )
        if state is None:
            raise CheckpointError(f"{key}=true: {path} holds {absent}: use the run's checkpoint.pt")
        getattr(learner, method)(state)
    counters = payload.get("counters", {})
    return {
        "path": str(Path(path).resolve()),
        "optimizer": bool(cfg.get("init_optimizer")),
        "replay": bool(cfg.get("init_replay")),
        "env_steps": int(counters.get("step", 0)),
        "updates": int(counters.get("updates", 0)),
    }
