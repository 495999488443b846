"""`f1exp-train [overrides]`: train an agent to race (agent=dreamer | sac | ppo | td3), as
configured in conf/.

The loop lives in f1exp/training/trainer.py; this entry point composes the config and runs it.
`resume=RUN_DIR` keeps writing into RUN_DIR (checkpoint, TensorBoard curves).
"""

from __future__ import annotations

import sys
from pathlib import Path

import hydra
from omegaconf import DictConfig

from f1exp.cli import entry_point, require_run_dir
from f1exp.config import CONF_DIR, set_search_root
from f1exp.sweep.callbacks import write_pending


def _train(cfg: DictConfig, run_dir: Path):
    from f1exp.training.trainer import train_objective

    return train_objective(cfg, run_dir)


@hydra.main(config_path=str(CONF_DIR), config_name="config", version_base=None)
def _main(cfg: DictConfig) -> float:
    """The final evaluation's trainer.objective, returned to Hydra (and its sweepers)."""
    return entry_point("f1exp-train", _train)(cfg)


def main() -> None:
    set_search_root()
    require_run_dir("f1exp-train", sys.argv[1:])
    resume = [a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("resume=")]
    if resume and not any(a.startswith("hydra.run.dir=") for a in sys.argv):
        sys.argv.append(f"hydra.run.dir={resume[-1]}")
    if resume:  # the run's own .hydra record stays as it was; each resume records its own
        sys.argv.append("hydra.output_subdir=.hydra/resumed_${now:%Y-%m-%d_%H-%M-%S}")
    try:
        _main()
    finally:  # a sweep with a failed job ends before Hydra's on_multirun_end: report it here
        write_pending()


if __name__ == "__main__":
    main()
