"""Fixtures of the DreamerV3 tests: the env's observation space, configs from conf/ with a tiny
model for speed, and random batches (pytest's importlib mode: helpers travel as fixtures)."""

from __future__ import annotations

from types import SimpleNamespace

import gymnasium as gym
import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from f1exp.config import compose
from f1exp.machine import cpu_features

# The machine has two cores shared with other test runs.
torch.set_num_threads(1)

FAST_DTYPE = "bfloat16" if cpu_features().fast_bfloat16 else "float32"

# Small shapes so that a train_step takes tens of milliseconds.
TINY_MODEL = {
    "deter": 64,
    "hidden": 16,
    "stoch": 8,
    "classes": 4,
    "units": 16,
    "enc_units": 16,
    "dec_units": 16,
    "blocks": 4,
}


def obs_space(beams: int = 108) -> gym.spaces.Dict:
    return gym.spaces.Dict(
        {
            "lidar": gym.spaces.Box(0.0, 1.0, (beams,), np.float32),
            "speed": gym.spaces.Box(-np.inf, np.inf, (1,), np.float32),
            "steering": gym.spaces.Box(-1.0, 1.0, (1,), np.float32),
            "prev_action": gym.spaces.Box(-1.0, 1.0, (2,), np.float32),
        }
    )


ACT_SPACE = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)


def make_cfg(model: str | dict = "tiny", encoder: str = "mlp", **agent_overrides):
    """The composed root config (agent=dreamer, `encoder`), with `model` a preset name or a
    dict of shapes, and `agent_overrides` (a__b=v for agent.a.b=v) applied on top."""
    overrides = [f"encoder={encoder}", "agent=dreamer"]
    # eager unless a test asks for torch.compile (tests/dreamer/test_compile.py does)
    agent_overrides.setdefault("compile", "false")
    # explicit: auto's probe would cost every agent that trains a second or more
    # (tests/dreamer/test_dtype_probe.py exercises auto). The dtype auto's rule allows here:
    # bfloat16 where the CPU has it in hardware, float32 where it is converted in software
    # (AVX2: an update many times slower); the bfloat16 tests set it themselves.
    agent_overrides.setdefault("compute_dtype", FAST_DTYPE)
    agent_overrides.setdefault("compute_world_model", "false")
    overrides += [f"agent.{k.replace('__', '.')}={v}" for k, v in agent_overrides.items()]
    if isinstance(model, str) and model != "tiny":
        overrides.append(f"model={model}")
    cfg = compose(overrides)
    OmegaConf.set_struct(cfg, False)  # tests replace whole nodes
    if model == "tiny":
        model = TINY_MODEL
    if isinstance(model, dict):
        cfg.model = OmegaConf.create(model)
    return cfg


def random_batch(space: gym.spaces.Dict, B: int = 4, T: int = 16, seed: int = 0) -> dict:
    gen = torch.Generator().manual_seed(seed)
    batch = {k: torch.rand(B, T, *s.shape, generator=gen) for k, s in space.spaces.items()}
    batch["action"] = torch.rand(B, T, 2, generator=gen) * 2 - 1
    batch["reward"] = torch.randn(B, T, generator=gen)
    batch["is_first"] = torch.zeros(B, T, dtype=torch.bool)
    batch["is_first"][:, 0] = True
    batch["is_first"][0, T // 2] = True
    batch["is_terminal"] = torch.zeros(B, T, dtype=torch.bool)
    batch["is_terminal"][0, T // 2 - 1] = True
    return batch


@pytest.fixture
def space() -> gym.spaces.Dict:
    return obs_space()


@pytest.fixture
def helpers():
    """The helper functions and constants above, for tests that build their own objects."""

    return SimpleNamespace(
        obs_space=obs_space,
        make_cfg=make_cfg,
        random_batch=random_batch,
        tiny_model=TINY_MODEL,
        act_space=ACT_SPACE,
    )
