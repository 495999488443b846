"""A stable-baselines3 algorithm as f1exp's learners use it: its networks, losses and buffers,
driven by f1exp's loop (never SB3's `learn()`), and its state as tensors and plain values (a
checkpoint is read weights-only).

`agent.algorithm` (conf/agent/sac.yaml, ppo.yaml) is a `_partial_` node naming the SB3 class
and its constructor's keywords; the model is built for the env's spaces without an env to step
(`SpacesOnly`): f1exp's vector env steps, the learner hands SB3 the transitions.
"""

from __future__ import annotations

from collections.abc import Mapping

import gymnasium as gym
import numpy as np
import torch
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf

# The buffer a model built only to act with gets (f1exp-eval, f1exp-drive, periodic evaluation
# rebuilds nothing): no room for the training run's replay.
ACTING_BUFFER = 1


class SpacesOnly(gym.Env):
    """The env's spaces, for SB3 to size its networks by; never reset or stepped."""

    def __init__(self, observation_space: gym.spaces.Space, action_space: gym.spaces.Space):
        self.observation_space, self.action_space = observation_space, action_space

    def reset(self, *, seed=None, options=None):
        raise RuntimeError("SpacesOnly is never reset: f1exp's vector env steps")

    def step(self, action):
        raise RuntimeError("SpacesOnly is never stepped: f1exp's vector env steps")


def build_model(cfg: DictConfig, obs_space, act_space, device, acting_only: bool = False):
    """The SB3 model `agent.algorithm` names, seeded by cfg.seed, logging into memory (the
    learner copies its figures into f1exp's TensorBoard tags)."""
    from stable_baselines3.common.logger import Logger

    node = cfg.agent.get("algorithm")
    if node is None:
        raise ValueError(f"agent={cfg.agent.get('name')}: agent.algorithm is missing")
    overrides = {}
    if acting_only and "buffer_size" in node:
        overrides["buffer_size"] = ACTING_BUFFER
    kwargs = OmegaConf.to_container(node, resolve=True)
    model = instantiate(
        {**kwargs, **overrides},
        _convert_="all",
    )(env=SpacesOnly(obs_space, act_space), seed=int(cfg.seed), device=str(device), verbose=0)
    model.set_logger(Logger(folder=None, output_formats=[]))
    return model


def take_metrics(model) -> dict[str, float]:
    """What the last `train` call recorded, as f1exp tags: train/actor_loss -> loss/actor,
    train/critic_loss -> loss/critic, ...; the rest stay under train/. Clears the record."""
    out = {}
    for key, value in model.logger.name_to_value.items():
        name = key.split("/", 1)[-1]
        if name == "loss":  # PPO: the sum it descends
            out["loss/total"] = float(value)
        elif name.endswith("_loss"):
            out[f"loss/{name[: -len('_loss')]}"] = float(value)
        elif name != "n_updates":
            out[f"train/{name}"] = float(value)
    for record in (model.logger.name_to_value, model.logger.name_to_count):
        record.clear()
    model.logger.name_to_excluded.clear()
    out["train/updates"] = float(model._n_updates)
    return out


def param_count(model) -> int:
    return sum(p.numel() for p in model.policy.parameters())


def _optimizers_and_variables(model) -> tuple[list[str], list[str]]:
    """SB3's own list of what it saves: the state dicts beside `policy` (its optimisers) and
    the tensors outside any module (SAC's log entropy coefficient)."""
    state_dicts, variables = model._get_torch_save_params()
    return [name for name in state_dicts if name != "policy"], list(variables)


def _attr(model, dotted: str):
    from stable_baselines3.common.save_util import recursive_getattr

    return recursive_getattr(model, dotted)


def model_state(model, with_optimizer: bool = True) -> dict:
    optimizers, variables = _optimizers_and_variables(model)
    state = {
        "policy": model.policy.state_dict(),
        "variables": {name: _attr(model, name).detach().clone() for name in variables},
        "updates": int(model._n_updates),
    }
    if with_optimizer:
        state["optimizer"] = {name: _attr(model, name).state_dict() for name in optimizers}
    return state


def load_model_state(model, state: Mapping, weights_only: bool = False) -> None:
    """`weights_only`: the networks alone (init_from=): optimisers and the update count stay
    fresh."""
    model.policy.load_state_dict(state["policy"])
    with torch.no_grad():
        for name, value in state["variables"].items():
            _attr(model, name).copy_(value)
    if weights_only:
        return
    for name, optimizer_state in state.get("optimizer", {}).items():
        _attr(model, name).load_state_dict(optimizer_state)
    model._n_updates = int(state["updates"])


def numpy_rng_state() -> dict:
    """numpy's global generator (SB3's buffers sample from it) as tensors and plain values."""
    name, keys, pos, has_gauss, cached = np.random.get_state()  # noqa: NPY002 - SB3's generator
    return {
        "name": name,
        "keys": torch.from_numpy(keys.astype(np.int64)),
        "pos": int(pos),
        "has_gauss": int(has_gauss),
        "cached": float(cached),
    }


def set_numpy_rng_state(state: Mapping) -> None:
    keys = state["keys"].numpy().astype(np.uint32)
    saved = (state["name"], keys, state["pos"], state["has_gauss"], state["cached"])
    np.random.set_state(saved)  # noqa: NPY002 - SB3's generator
