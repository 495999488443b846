"""Where the config lives and how code outside a Hydra app composes it."""

from __future__ import annotations

import copy
import os
import warnings
from collections.abc import Sequence
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

REPO_ROOT = Path(__file__).resolve().parents[1]
# In a checkout conf/, experiments/ and sweeps/ sit beside the package; an installed wheel
# carries them inside it (pyproject.toml, force-include).
CONFIG_ROOT = (
    REPO_ROOT
    if (REPO_ROOT / "conf" / "config.yaml").is_file()
    else Path(__file__).parent / "_config"
)
CONF_DIR = CONFIG_ROOT / "conf"


def cores() -> int:
    """The CPU cores this process may use."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()


# How many jobs of a sweep share this machine's cores, where the launcher knows it and the job's
# config does not (hydra/launcher=submitit_local runs all of a sweep's jobs at once).
PARALLEL_JOBS = "F1EXP_PARALLEL_JOBS"
# The file that marks a joblib sweep as stopping (hydra_plugins/f1exp_launchers/joblib_stop.py):
# set for its jobs, which then end as stopped instead of exiting, and do not start once it exists.
SWEEP_STOP = "F1EXP_SWEEP_STOP"


def presets(group: str) -> str:
    """The presets of experiments/ or sweeps/, a line each with its first comment line (for
    --help: ${f1exp_presets:experiments})."""
    lines = []
    for path in sorted((CONFIG_ROOT / group).glob("*.yaml")):
        about = next(
            (
                line.lstrip("# ").strip()
                for line in path.read_text().splitlines()
                if line.startswith("#") and "@package" not in line
            ),
            "",
        )
        lines.append(f"  {group}={path.stem}".ljust(30) + about)
    return "\n".join(lines) or "  (none)"


def about(entry: str) -> str:
    """The entry point's own description (its module docstring), for --help."""
    import importlib

    return (importlib.import_module(f"f1exp.{entry}").__doc__ or entry).strip()


OmegaConf.register_new_resolver("f1exp_presets", presets, replace=True)
OmegaConf.register_new_resolver("f1exp_about", about, replace=True)


# hydra/launcher=ray from `uv run`: Ray would have uv build a fresh environment for its workers
# (a download, minutes); they run in this one.
os.environ.setdefault("RAY_ENABLE_UV_RUN_RUNTIME_ENV", "0")


# ${f1exp_cores:} in the config (conf/hydra/launcher/joblib.yaml)
OmegaConf.register_new_resolver("f1exp_cores", cores, replace=True)
# ${f1exp_repo:}: the checkout's root, to find data beside it (conf/track/circuit.yaml)
OmegaConf.register_new_resolver("f1exp_repo", lambda: str(REPO_ROOT), replace=True)
# conf/hydra/launcher/joblib.yaml replaces the plugin's defaults under the plugin's own name (so
# `hydra/launcher=joblib` is ours); Hydra checks it against the plugin's schema, which is what
# we want, and warns that this matching by name is deprecated: in every process that composes.
warnings.filterwarnings(
    "ignore", message=r"\s*'hydra/(launcher|sweeper)/\w+' is validated against ConfigStore schema"
)


def set_search_root() -> None:
    """Let conf/config.yaml find experiments/ and sweeps/: its hydra.searchpath reads F1EXP_ROOT."""
    os.environ.setdefault("F1EXP_ROOT", str(CONFIG_ROOT))


def compose(overrides: Sequence[str] = ()) -> DictConfig:
    """The same config the entry points compose, from Python (Hydra's compose API): a fresh
    copy each call, the caller's to change."""
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    set_search_root()
    if GlobalHydra.instance().is_initialized():  # inside a running Hydra app: its search path
        return hydra_compose(config_name="config", overrides=list(overrides))
    # Composing walks every group's defaults and reads their YAML (about half a second); a
    # process that composes the same overrides again (tests, evaluations over many circuits)
    # gets a copy of the first result, until a config file changes.
    key = (tuple(overrides), os.environ["F1EXP_ROOT"], config_files_state())
    if key not in _COMPOSED:
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base=None):
            if len(_COMPOSED) >= COMPOSED_KEPT:
                _COMPOSED.pop(next(iter(_COMPOSED)))  # the oldest
            _COMPOSED[key] = hydra_compose(config_name="config", overrides=list(overrides))
    return copy.deepcopy(_COMPOSED[key])


_COMPOSED: dict[tuple, DictConfig] = {}
COMPOSED_KEPT = 64  # distinct override lists compose() keeps


def config_files_state() -> tuple:
    """Every config file compose() may read (conf/ and the search root's experiments/ and
    sweeps/ groups), with its modification time: a changed, added or removed file composes
    afresh."""
    root = Path(os.environ.get("F1EXP_ROOT", CONFIG_ROOT))
    files = [*CONF_DIR.rglob("*.yaml"), *(root / "experiments").rglob("*.yaml")]
    files += (root / "sweeps").rglob("*.yaml")
    return tuple(sorted((str(f), f.stat().st_mtime_ns) for f in files))


def group_option(group: str, option: str, *overrides: str) -> DictConfig:
    """The node of one option of a config group (`group_option("track", "oval")`), composed as
    the entry points compose it (its defaults list applied, interpolations resolved), editable."""
    node = compose([f"{group}={option}", *overrides])[group]
    return OmegaConf.create(OmegaConf.to_container(node, resolve=True))
