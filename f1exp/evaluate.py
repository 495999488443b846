"""`f1exp-eval agent=ftg|dreamer [checkpoint=PATH] track=...`: evaluation episodes -> results.json.

Each episode starts as cfg.eval.start says (default: on the centerline at s = 0, facing along it)
and ends after cfg.eval.laps laps, a collision, driving the wrong way, or at the time limit
(cfg.eval.time_limit s, or auto: laps x track length / cfg.eval.min_mean_speed); each record
says which (end_reason), and an episode the clock cut short of its laps is a warning. Episode k
runs with seed + k (env and policy alike): the same command gives the same results.json. With a
checkpoint, the env observes and acts under the checkpoint's observation contract (its env.lidar,
env.speed_scale and env.action: f1exp.evaluation.adoption). The run directory gets results.json
({"provenance": {..., "seeds": [...]}, "episodes": [...], "summary": {...}, "end_reasons":
{...}}) and one trajectory PNG per episode (eval.video=true: an MP4 and a GIF of each too,
f1exp/evaluation/video.py). With eval.num_envs=N (eval.workers=process for one process each)
N episodes run side by side.
"""

from __future__ import annotations

import json
import logging
from pathlib import Path

import hydra
from omegaconf import DictConfig

from f1exp.cli import entry_point
from f1exp.config import CONF_DIR, set_search_root
from f1exp.run_record import Outcome
from f1exp.sweep.callbacks import write_pending

log = logging.getLogger(__name__)


def evaluate(cfg: DictConfig, out_dir: Path) -> dict:
    from hydra.core.hydra_config import HydraConfig

    from f1exp.agents.build import device_of
    from f1exp.evaluation import evaluation_config, run_episodes, summarize
    from f1exp.evaluation.adoption import adopt_checkpoint_contract
    from f1exp.evaluation.provenance import provenance, refuse_ignored_overrides
    from f1exp.evaluation.record import end_reasons, warn_cut_short
    from f1exp.evaluation.video import default_folder

    hydra = HydraConfig.get() if HydraConfig.initialized() else None
    refuse_ignored_overrides(cfg)
    cfg = adopt_checkpoint_contract(cfg)  # a checkpoint drives under its own contract
    device = device_of(cfg)
    cfg = evaluation_config(cfg)
    default_folder(cfg, out_dir)  # eval.video: the videos beside results.json
    track, episodes = run_episodes(cfg, device)
    for k, result in enumerate(episodes):
        laps = [round(t, 2) for t in result.lap_times]
        log.info(
            "episode %d (seed %s): laps %d, lap times %s, progress %.3f, ended by %s, %d steps",
            *(k, result.seed, result.laps, laps, result.progress, result.end_reason, result.steps),
        )
        if cfg.eval.render_png:
            from f1exp.sim.render import save_trajectory_png

            title = f"{cfg.agent.name} on {track.name}: {result.laps} laps {laps} s"
            png = out_dir / f"trajectory_{k}.png"
            save_trajectory_png(track, result.trajectory, result.speeds, png, title=title)
    warn_cut_short(episodes, int(cfg.eval.laps), "eval")
    sim = hydra.runtime.choices.get("sim") if hydra else None
    results = {
        "provenance": {
            **provenance(cfg, sim, track.name, device),
            "seeds": [e.seed for e in episodes],
        },
        "episodes": [e.to_json() for e in episodes],
        "summary": summarize(episodes),
        "end_reasons": end_reasons(episodes),
    }
    (out_dir / "results.json").write_text(json.dumps(results, indent=2))
    log.info("summary: %s", results["summary"])
    log.info("wrote %s", out_dir / "results.json")
    return results


def _evaluate(cfg: DictConfig, out_dir: Path) -> Outcome:
    from f1exp.evaluation.record import OBJECTIVES, objective

    if cfg.eval.objective not in OBJECTIVES:
        raise ValueError(f"eval.objective must be one of {OBJECTIVES}, got {cfg.eval.objective!r}")
    summary = evaluate(cfg, out_dir)["summary"]
    value = objective(summary, str(cfg.eval.objective), cfg.eval.time_limit)
    return Outcome(value, {"objective_name": str(cfg.eval.objective), **summary})


@hydra.main(config_path=str(CONF_DIR), config_name="config", version_base=None)
def _main(cfg: DictConfig) -> float:
    """The summary's eval.objective, returned to Hydra (and its sweepers)."""
    return entry_point("f1exp-eval", _evaluate)(cfg)


def main() -> None:
    set_search_root()
    try:
        _main()
    finally:  # a sweep with a failed job ends before Hydra's on_multirun_end: report it here
        write_pending()


if __name__ == "__main__":
    main()
