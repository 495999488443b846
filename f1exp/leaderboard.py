"""`f1exp-leaderboard agent=ftg|pure_pursuit|wall_follow|dreamer [checkpoint=PATH]
[leaderboard.circuits=all|[A,B]] [sim=...]`: one driver on a set of real circuits.

Each circuit is run leaderboard.seeds times (run j with seed + j x eval.episodes). Writes
leaderboard.md (one row per circuit: clean runs of all seeds, clean laps, the median and range of
the runs' fastest laps, its ratio to the raceline's lap time, collisions, progress, and the
totals: circuits clean on every seed and on at least one), leaderboard.csv, trajectories.png
and results.json (provenance, every episode with its seed and end reason) to leaderboard.out or
the run directory; the same command writes the same results.json.
Returns the median ratio to Hydra (inf without any lap). Its config is f1exp's with the preset
experiments/leaderboard.yaml (leaderboard.*, track=circuit, the 8 m/s speed envelope, 1 episode
of 2 laps per circuit), which main() chooses unless the command line names another preset. A
checkpoint drives under its own observation contract (f1exp.evaluation.adoption).
"""

from __future__ import annotations

import json
import logging
import sys
from pathlib import Path

import hydra
from omegaconf import DictConfig

from f1exp.cli import entry_point
from f1exp.config import CONF_DIR, set_search_root

log = logging.getLogger(__name__)


def leaderboard(cfg: DictConfig, run_dir: Path) -> dict:
    from hydra.core.hydra_config import HydraConfig

    from f1exp.agents.build import device_of
    from f1exp.evaluation.adoption import adopt_checkpoint_contract
    from f1exp.evaluation.leaderboard import run_leaderboard, totals
    from f1exp.evaluation.leaderboard_report import (
        csv_rows,
        markdown,
        save_grid_png,
        write_csv,
    )
    from f1exp.evaluation.provenance import provenance, refuse_ignored_overrides
    from f1exp.evaluation.record import warn_cut_short
    from f1exp.evaluation.video import default_folder

    refuse_ignored_overrides(cfg)
    cfg = adopt_checkpoint_contract(cfg)  # a checkpoint drives under its own contract
    hydra_cfg = HydraConfig.get() if HydraConfig.initialized() else None
    sim = hydra_cfg.runtime.choices.get("sim") if hydra_cfg else None
    out = Path(cfg.leaderboard.out) if cfg.leaderboard.out is not None else run_dir
    out.mkdir(parents=True, exist_ok=True)
    default_folder(cfg, out)  # eval.video: each circuit's videos beside the table
    device = device_of(cfg)
    title = f"{cfg.agent.name} on sim={sim or cfg.sim._target_}"

    def write(rows) -> None:  # after every circuit: a run stopped early keeps its rows
        r = rows[-1]
        log.info("%s: %d/%d clean runs, %d/%d laps, lap %s s, ratio %s", r.name, r.clean_runs,
                 r.seeds, r.clean_laps, r.laps_wanted, r.lap_time, r.ratio)  # fmt: skip
        warn_cut_short(r.episodes, int(cfg.eval.laps), r.name)
        (out / "leaderboard.md").write_text(markdown(rows, title))
        write_csv(rows, out / "leaderboard.csv")
        save_grid_png(rows, out / "trajectories.png", title, int(cfg.leaderboard.grid_columns))

    rows = run_leaderboard(cfg, device, on_row=write)
    summary = totals(rows)
    results = {
        "provenance": provenance(cfg, sim, "leaderboard", device),
        "summary": summary,
        "circuits": [
            {
                **row,
                "seeds": [e.seed for e in r.episodes],
                "episodes": [e.to_json() for e in r.episodes],
            }
            for row, r in zip(csv_rows(rows), rows, strict=True)
        ],
    }
    (out / "results.json").write_text(json.dumps(results, indent=2))
    log.info("totals: %s", summary)
    log.info("wrote %s", out / "leaderboard.md")
    return summary


def _leaderboard(cfg: DictConfig, run_dir: Path) -> float:
    median = leaderboard(cfg, run_dir)["median_ratio"]
    return float("inf") if median is None else float(median)


PRESET = "experiments=leaderboard"


@hydra.main(config_path=str(CONF_DIR), config_name="config", version_base=None)
def _main(cfg: DictConfig) -> float:
    """The median ratio to the raceline, returned to Hydra (and its sweepers)."""
    return entry_point("f1exp-leaderboard", _leaderboard)(cfg)


def main() -> None:
    set_search_root()
    if not any(arg.lstrip("+").startswith("experiments=") for arg in sys.argv[1:]):
        sys.argv.insert(1, PRESET)
    _main()


if __name__ == "__main__":
    main()
