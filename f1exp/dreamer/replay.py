"""Replay of N parallel env streams and the train-ratio schedule.

`Replay` keeps one ring buffer per env stream (all streams advance together, one `add` per
vector-env step) and samples B x T sequences uniformly over all streams and start positions.
Sequences run across episode boundaries; the is_first flags inside them tell the RSSM where to
reset, and the oldest steps are overwritten first once `capacity` is reached.

Stored bytes per step (one stream): the LiDAR key as uint16 of its normalised range in [0, 1]
(2 bytes per beam, resolution 1 / 65535 of max range, 0.46 mm at 30 m), every other observation
key, the action and the reward as float32 (4 bytes per value), is_first and is_terminal as bool
(1 byte each). With the env's keys, lidar (108,), speed (1,), steering (1,), prev_action (2,) and
2 actions: 108 x 2 + 4 x 4 + 2 x 4 + 4 + 2 = 246 bytes per step (`bytes_per_step`).

`Ratio` turns a train ratio (replayed steps per env step, reference `run.train_ratio`) into the
number of updates due: train_ratio / (B x T) updates per env step, the fraction carried over.

Use: `replay = Replay.from_config(cfg.agent.replay, obs_space, act_space, num_envs)`,
`replay.add(step)` once per vector-env step, `batch = replay.sample(device)` for train_step.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np
import torch

# uint16 code of a normalised LiDAR range in [0, 1].
LIDAR_LEVELS = np.iinfo(np.uint16).max


class Replay:
    def __init__(
        self,
        obs_space: gym.spaces.Dict,
        act_dim: int,
        num_envs: int,
        capacity: int,
        batch: int,
        length: int,
        lidar_key: str = "lidar",
        seed: int | None = None,
    ):
        if capacity < num_envs:
            raise ValueError(f"agent.replay.capacity={capacity} < num_envs={num_envs}")
        if capacity // num_envs < length:
            raise ValueError(
                f"agent.replay.capacity={capacity} holds {capacity // num_envs} "
                f"steps per env stream, fewer than agent.replay.length={length}"
            )
        self.batch, self.length = batch, length
        self.num_envs = num_envs
        self.size = capacity // num_envs  # steps per stream
        self.lidar_key = lidar_key if lidar_key in obs_space.spaces else None
        self.specs: dict[str, tuple[tuple[int, ...], np.dtype]] = {}
        for key, space in obs_space.spaces.items():
            dtype = np.uint16 if key == self.lidar_key else np.float32
            self.specs[key] = (tuple(space.shape), np.dtype(dtype))
        self.specs["action"] = ((act_dim,), np.dtype(np.float32))
        self.specs["reward"] = ((), np.dtype(np.float32))
        self.specs["is_first"] = ((), np.dtype(bool))
        self.specs["is_terminal"] = ((), np.dtype(bool))
        self.data = {
            k: np.zeros((num_envs, self.size, *shape), dtype)
            for k, (shape, dtype) in self.specs.items()
        }
        self.pos = 0  # next write index in every stream
        self.count = 0  # filled steps per stream
        self.rng = np.random.default_rng(seed)

    @property
    def bytes_per_step(self) -> int:
        return sum(int(np.prod(shape)) * dtype.itemsize for shape, dtype in self.specs.values())

    def __len__(self) -> int:
        return self.count * self.num_envs

    def _encode(self, key: str, value: np.ndarray) -> np.ndarray:
        if key != self.lidar_key:
            return value
        if not np.all((value >= 0.0) & (value <= 1.0)):  # also catches NaN
            raise ValueError(
                f"replay: {key!r} must lie in [0, 1] (normalised ranges), got "
                f"min {np.nanmin(value)}, max {np.nanmax(value)}"
            )
        return np.rint(value * LIDAR_LEVELS).astype(np.uint16)

    def add(self, step: Mapping[str, Any]) -> None:
        """Store one step of every stream: each field shaped (num_envs, *shape)."""
        for key, (shape, _) in self.specs.items():
            if key not in step:
                raise KeyError(f"replay.add: missing field {key!r} (needs {sorted(self.specs)})")
            value = np.asarray(step[key])
            if value.shape != (self.num_envs, *shape):
                raise ValueError(
                    f"replay.add: {key!r} has shape {value.shape}, expected "
                    f"{(self.num_envs, *shape)}"
                )
            self.data[key][:, self.pos] = self._encode(key, value)
        self.pos = (self.pos + 1) % self.size
        self.count = min(self.count + 1, self.size)

    @classmethod
    def from_config(
        cls,
        cfg: Any,
        obs_space: gym.spaces.Dict,
        act_space: gym.spaces.Box,
        num_envs: int,
        seed: int | None = None,
    ) -> Replay:
        """From the agent.replay config node (capacity, batch, length, lidar_key)."""
        if not isinstance(act_space, gym.spaces.Box) or len(act_space.shape) != 1:
            raise ValueError(f"replay needs a 1-D Box action space, got {act_space}")
        try:
            return cls(
                obs_space,
                act_space.shape[0],
                num_envs,
                int(cfg.capacity),
                int(cfg.batch),
                int(cfg.length),
                str(cfg.lidar_key),
                seed,
            )
        except AttributeError as err:
            raise KeyError(f"agent.replay lacks a key (conf/agent/dreamer.yaml): {err}") from err

    def sample(
        self,
        device: torch.device | str | None = None,
        batch: int | None = None,
        length: int | None = None,
    ) -> dict[str, torch.Tensor]:
        """`batch` x `length` sequences (default: the configured ones) as tensors on `device`
        (CPU if None), uniform over streams and start steps; observations float32."""
        arrays = self.sample_arrays(batch or self.batch, length or self.length)
        return {k: torch.from_numpy(v).to(device or "cpu") for k, v in arrays.items()}

    def sample_arrays(self, batch: int, length: int) -> dict[str, np.ndarray]:
        """The same as numpy arrays."""
        if self.count < length:
            raise ValueError(
                f"replay holds {self.count} steps per stream, fewer than the "
                f"sequence length {length}"
            )
        stream = self.rng.integers(0, self.num_envs, batch)
        start = self.rng.integers(0, self.count - length + 1, batch)
        oldest = (self.pos - self.count) % self.size
        index = (oldest + start[:, None] + np.arange(length)[None]) % self.size
        out = {k: v[stream[:, None], index] for k, v in self.data.items()}
        if self.lidar_key is not None:
            out[self.lidar_key] = out[self.lidar_key].astype(np.float32) / LIDAR_LEVELS
        return out

    def state_dict(self) -> dict:
        filled = slice(None) if self.count == self.size else slice(0, self.count)
        # Tensors, not numpy arrays: checkpoints are read weights-only (f1exp.checkpoint)
        return {
            "data": {k: torch.from_numpy(v[:, filled].copy()) for k, v in self.data.items()},
            "pos": self.pos,
            "count": self.count,
            "rng": self.rng.bit_generator.state,
        }

    def load_state_dict(self, state: Mapping) -> None:
        count = int(state["count"])
        for key, value in state["data"].items():
            value = value.numpy() if isinstance(value, torch.Tensor) else np.asarray(value)
            if key not in self.data:
                raise KeyError(f"replay state has unknown field {key!r}")
            if value.shape[0] != self.num_envs or value.shape[2:] != self.data[key].shape[2:]:
                raise ValueError(
                    f"replay state {key!r} shape {value.shape} does not fit {self.data[key].shape}"
                )
            if count > self.size:
                raise ValueError(f"replay state holds {count} steps per stream > {self.size}")
            self.data[key][:, : value.shape[1]] = value
        self.pos, self.count = int(state["pos"]), count
        self.rng.bit_generator.state = state["rng"]


class Ratio:
    """Updates due for a train ratio, as the reference's elements.when.Ratio: the first call
    anchors at its step and returns 1; later calls return int((step - prev) x rate) and advance
    prev by exactly that many updates' worth of steps, so fractions carry over.

    `train_ratio` = replayed steps per env step; `batch_steps` = B x T replayed per update."""

    def __init__(self, train_ratio: float, batch_steps: int):
        if train_ratio < 0:
            raise ValueError(f"train_ratio must be >= 0, got {train_ratio}")
        if batch_steps <= 0:
            raise ValueError(f"batch_steps (B x T) must be > 0, got {batch_steps}")
        self.rate = train_ratio / batch_steps  # updates per env step
        self.prev: float | None = None

    def __call__(self, env_steps: int) -> int:
        if self.rate == 0:
            return 0
        if self.prev is None:
            self.prev = float(env_steps)
            return 1
        due = int((env_steps - self.prev) * self.rate)
        self.prev += due / self.rate
        return due

    def state_dict(self) -> dict:
        return {"rate": self.rate, "prev": self.prev}

    def load_state_dict(self, state: Mapping) -> None:
        self.rate, self.prev = float(state["rate"]), state["prev"]
