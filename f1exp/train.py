"""`f1exp-train [overrides]`: train a DreamerV3 agent to race, as configured in conf/.

The loop lives in f1exp/training/trainer.py; this entry point composes the config and runs it.
`resume=RUN_DIR` keeps writing into RUN_DIR (checkpoint, TensorBoard curves).
"""

from __future__ import annotations

import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from f1exp.config import CONF_DIR, set_search_root


@hydra.main(config_path=str(CONF_DIR), config_name="config", version_base=None)
def _main(cfg: DictConfig) -> None:
    from f1exp.training.trainer import train

    train(cfg, Path(HydraConfig.get().runtime.output_dir))


def main() -> None:
    set_search_root()
    resume = [a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("resume=")]
    if resume and not any(a.startswith("hydra.run.dir=") for a in sys.argv):
        sys.argv.append(f"hydra.run.dir={resume[-1]}")
    _main()


if __name__ == "__main__":
    main()
