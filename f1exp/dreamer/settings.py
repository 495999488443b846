"""Read-only attribute views of the `agent` and `model` config nodes.

The YAML files (conf/agent/dreamer.yaml, conf/model/*.yaml) are the only place the settings
are written down; the constructors that use them are their schema. A key the code reads but the
config lacks fails with its full name.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any

from omegaconf import DictConfig, OmegaConf


class Settings(Mapping):
    """Plain values of a config node, read as attributes (`agent.opt.lr`) or unpacked (`**`)."""

    def __init__(self, values: Mapping, where: str) -> None:
        self._values = dict(values)
        self._where = where

    def __getattr__(self, key: str) -> Any:
        if key.startswith("__"):  # copy, pickle and friends probe for optional hooks
            raise AttributeError(key)
        try:
            return self[key]
        except KeyError:
            group = self._where.split(".")[0]
            raise AttributeError(
                f"config key {self._where}.{key} is missing (conf/{group}/*.yaml)"
            ) from None

    def __getitem__(self, key: str) -> Any:
        value = self._values[key]
        return Settings(value, f"{self._where}.{key}") if isinstance(value, Mapping) else value

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def __repr__(self) -> str:
        return f"Settings({self._where}: {self._values})"


def node(cfg: Any, key: str) -> dict:
    """cfg[key] as plain, resolved values (cfg a DictConfig or a dict of the root config)."""
    value = cfg.get(key) if isinstance(cfg, Mapping | DictConfig) else getattr(cfg, key, None)
    if value is None:
        raise KeyError(f"config node {key!r} is missing (conf/{key}/*.yaml)")
    if OmegaConf.is_config(value):
        value = OmegaConf.to_container(value, resolve=True)
    return dict(value)


def settings(cfg: Any, key: str) -> Settings:
    return Settings(node(cfg, key), key)
