"""What every entry point does around its job: check the composed config before anything is
built, turn a user's mistake into one line naming the key, file or value (exit status 2), and
leave no empty run folder behind. F1EXP_DEBUG=1 shows the traceback instead."""

from __future__ import annotations

import os
import shutil
import socket
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, ListConfig, OmegaConf

from f1exp.config import SWEEP_STOP

DEBUG = "F1EXP_DEBUG"
# Counts that must be at least 1 (or 0) whatever the experiment; every other number is checked
# by the object that uses it, with its key in the message.
AT_LEAST = {
    "trainer.steps": 1,
    "trainer.num_envs": 1,
    "trainer.log_every": 1,
    "trainer.eval_every": 1,
    "trainer.checkpoint_every": 1,
    "trainer.prefill_steps": 0,
    "trainer.train_after": 0,
    "eval.episodes": 1,
    "eval.laps": 1,
    "eval.num_envs": 1,
    "env.lidar.beams": 1,
    "env.lidar.downsample": 1,
    "seed": 0,
}


class ConfigValueError(ValueError):
    """A config value of the wrong type or out of range; the message names the key."""


def entry_point(name: str, job: Callable[[DictConfig, Path], Any]) -> Callable[[DictConfig], Any]:
    """The function @hydra.main wraps: check the config, run `job(cfg, run_dir)` (an Outcome,
    or just the objective), keep the run's record (run.json), return the objective to Hydra.

    A single run that fails exits with one line (status 2). A job of a multirun raises
    instead, so Hydra marks it failed and its launcher goes on with the others; its folder and
    record stay for the sweep report."""

    def run(cfg: DictConfig) -> Any:
        from hydra.core.hydra_config import HydraConfig
        from hydra.types import RunMode

        from f1exp import run_record

        hydra = HydraConfig.get()
        run_dir = Path(hydra.runtime.output_dir)
        multirun = hydra.mode == RunMode.MULTIRUN
        run_record.start(run_dir, name, list(hydra.overrides.task), _choices(hydra), _job(hydra))
        sweep_stop = os.environ.get(SWEEP_STOP) if multirun else None
        if sweep_stop and Path(sweep_stop).exists():  # queued behind jobs that were stopped
            run_record.finish(run_dir, "stopped", error="the sweep was stopped before it began")
            return None
        try:
            check_config(cfg, hydra.overrides.task)
            outcome = job(cfg, run_dir)
        except KeyboardInterrupt:
            if not sweep_stop:
                raise
            # a joblib sweep's Ctrl-C before the trainer took the signal over: nothing to keep
            run_record.finish(run_dir, "stopped", error="stopped by SIGINT before training")
            print(f"{name}: job {hydra.job.num} stopped by SIGINT before training", file=sys.stderr)
            return None
        except Exception as err:  # noqa: BLE001 - every failure becomes one line, or a traceback
            code = getattr(err, "exit_code", None)  # a run stopped on a signal: 128 + signal
            if code is not None:  # not a mistake: say what happened and how to go on
                run_record.finish(run_dir, "stopped", error=str(err))
                print(f"{name}: {err}", file=sys.stderr)
                handover = getattr(err, "handover", None)
                if handover is not None:  # the cluster's own handler (submitit: requeue)
                    handover()
                if sweep_stop:  # a job that exits makes joblib kill its siblings mid-checkpoint:
                    return None  # the launcher ends the sweep once every job has stopped
                sys.exit(code)
            run_record.finish(run_dir, "failed", error=one_line(err))
            if os.environ.get(DEBUG):
                raise
            if multirun:
                print(f"{name}: job {hydra.job.num} failed: {one_line(err)}", file=sys.stderr)
                raise JobFailed(f"{run_dir}: {one_line(err)}") from None
            remove_if_empty(run_dir)
            fail(name, one_line(err))
        if not isinstance(outcome, run_record.Outcome):  # its figure alone, a summary, nothing
            outcome = _as_outcome(outcome)
        run_record.finish(
            run_dir, "completed", objective=outcome.objective, details=outcome.details
        )
        return outcome.objective

    return run


def _as_outcome(value: Any):
    from f1exp.run_record import Outcome

    if isinstance(value, int | float) and not isinstance(value, bool):
        return Outcome(float(value))
    return Outcome(None, dict(value) if isinstance(value, dict) else {})


class JobFailed(RuntimeError):
    """One job of a sweep failed (its one-line reason is in its run.json and its log)."""


def _choices(hydra) -> dict:
    return {k: v for k, v in hydra.runtime.choices.items() if not k.startswith("hydra/")}


def _job(hydra) -> dict:
    launcher = str(hydra.launcher.get("_target_", "")).rsplit(".", 1)[-1]
    num = hydra.job.get("num")
    return {
        "num": num,
        "id": str(hydra.job.get("id")),
        "launcher": launcher or "BasicLauncher",
        "host": socket.gethostname(),
        "pid": os.getpid(),
    }


def fail(name: str, message: str, code: int = 2) -> None:
    print(f"{name}: error: {message}  ({DEBUG}=1 for the traceback)", file=sys.stderr)
    sys.exit(code)


def one_line(err: BaseException) -> str:
    text = " ".join(line.strip() for line in str(err).splitlines() if line.strip())
    kind = type(err).__name__
    return text if text.startswith(kind) else f"{kind}: {text}"


def remove_if_empty(run_dir: Path) -> None:
    """Delete a run folder that holds only what Hydra wrote on starting (.hydra, the log)."""
    if not run_dir.is_dir():
        return
    started = (".hydra", "run.json")
    produced = [p for p in run_dir.iterdir() if p.name not in started and p.suffix != ".log"]
    if not produced:
        shutil.rmtree(run_dir, ignore_errors=True)


def check_config(cfg: DictConfig, overrides: list[str]) -> None:
    """Before any env or model is built: no value left missing (???), every key=value from
    the command line of the type its default has, the counts of AT_LEAST in range."""
    _check_optional_groups(overrides)
    missing = sorted(OmegaConf.missing_keys(cfg))
    if missing:
        raise ConfigValueError(
            f"missing config value(s) {missing}: give them on the command line, "
            f"e.g. {missing[0]}=..."
        )
    defaults = _defaults_for(overrides)
    for override in overrides:
        key, _, _ = override.partition("=")
        key = key.lstrip("+~")
        if "/" in key or "@" in key or key.startswith("hydra.") or defaults is None:
            continue
        if OmegaConf.select(defaults, key, default=None) is None:
            continue  # a group choice, a new key (+key=...) or a default of null
        _check_type(key, OmegaConf.select(defaults, key), OmegaConf.select(cfg, key))
    for key, low in AT_LEAST.items():
        value = OmegaConf.select(cfg, key, default=None)
        if value is None:
            continue
        whole = isinstance(value, int | float) and not isinstance(value, bool)
        if not (whole and float(value).is_integer() and value >= low):
            raise ConfigValueError(f"{key}={value!r}: must be an integer >= {low}")


# Groups that are optional in conf/config.yaml: Hydra composes nothing, silently, for an
# option that does not exist.
OPTIONAL_GROUPS = ("experiments", "sweeps", "ros")


def _check_optional_groups(overrides: list[str]) -> None:
    from f1exp.config import CONF_DIR, CONFIG_ROOT

    for override in overrides:
        key, _, value = override.partition("=")
        key = key.lstrip("+~")
        if key in OPTIONAL_GROUPS and value not in ("null", ""):
            folder = (CONF_DIR if key == "ros" else CONFIG_ROOT) / key
            options = sorted(p.stem for p in folder.glob("*.yaml"))
            if value not in options:
                raise ConfigValueError(f"{key}={value}: no such option; choose from {options}")


def _defaults_for(overrides: list[str]) -> DictConfig | None:
    """The config composed with the command line's group choices alone: each key's default."""
    from f1exp.config import compose

    choices = [o for o in overrides if "=" in o and "." not in o.partition("=")[0]]
    try:
        return compose(choices)
    except Exception:  # noqa: BLE001 - the real composition already succeeded; skip the check
        return None


def _check_type(key: str, default: Any, value: Any) -> None:
    def kind(v):
        if isinstance(v, bool):
            return "a boolean"
        if isinstance(v, int | float):
            return "a number"
        if isinstance(v, ListConfig | list):
            return "a list"
        if isinstance(v, DictConfig | dict):
            return "a config node"
        return None  # strings and None accept anything the object behind them can read

    want = kind(default)
    if want is None or value is None:
        return
    if want == "a number" and isinstance(default, int) and isinstance(value, float):
        if not value.is_integer():
            raise ConfigValueError(f"{key}={value!r}: must be an integer (default {default})")
        return
    if kind(value) != want:
        raise ConfigValueError(f"{key}={value!r}: must be {want} (default {default!r})")


def require_run_dir(name: str, argv: list[str]) -> None:
    """resume=RUN_DIR must name an existing run with a checkpoint: checked before Hydra
    creates any folder, so a typo creates nothing."""
    resume = [a.split("=", 1)[1] for a in argv if a.startswith("resume=")]
    if resume and resume[-1] not in ("null", "None"):
        path = Path(resume[-1])
        if not (path / "checkpoint.pt").is_file():
            what = "is not a folder" if not path.is_dir() else "holds no checkpoint.pt"
            fail(name, f"resume={path}: {what} (give the run folder f1exp-train wrote)")
