"""Evaluation during training: the current agent, deterministic, on a configurable set of tracks.

`trainer.eval.tracks` names them: `train` (the training track), the name of any conf/track/
option (e.g. `oval`), or `csv:PATH` for a centerline file.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from omegaconf import DictConfig, OmegaConf

from f1exp.config import CONF_DIR
from f1exp.envs.factory import build_env
from f1exp.rollout import evaluation_config, run_episode


def track_config(name: str, cfg: DictConfig) -> DictConfig:
    if name == "train":
        return cfg.track
    if name.startswith("csv:"):
        node = OmegaConf.load(CONF_DIR / "track" / "csv.yaml")
        node.path = name[len("csv:") :]
        return node
    path = CONF_DIR / "track" / f"{name}.yaml"
    if not path.exists():
        raise ValueError(f"trainer.eval.tracks: no track config {path} for {name!r}")
    return OmegaConf.load(path)


class PeriodicEvaluator:
    def __init__(self, cfg: DictConfig, agent, device, run_dir: Path) -> None:
        from f1exp.dreamer.policy import DreamerPolicy

        ev = cfg.trainer.eval
        base = evaluation_config(cfg)
        base.eval.laps = int(ev.laps)
        base.env.max_laps = int(ev.laps)
        self.envs = {}
        for name in ev.tracks:
            c = base.copy()
            c.track = track_config(str(name), cfg)
            c.track.new_each_episode = False
            self.envs[str(name)] = build_env(c)
        self.policy = DreamerPolicy(agent, device, explore=False)
        self.episodes = int(ev.episodes)
        self.seed = int(cfg.seed)
        self.run_dir = run_dir

    def __call__(self, step: int, logger) -> dict:
        """Run the episodes, log eval/* (the first track untagged, the others by name)."""
        from f1exp.sim.render import render_topdown

        summary = {}
        for k, (name, env) in enumerate(self.envs.items()):
            results = [
                run_episode(env, self.policy, seed=self.seed + i) for i in range(self.episodes)
            ]
            prefix = "eval" if k == 0 else f"eval_{name}"
            progress = float(np.mean([r.progress for r in results]))
            collision_rate = float(np.mean([r.collision for r in results]))
            lap_times = [t for r in results for t in r.lap_times]
            logger.scalar(f"{prefix}/progress", progress, step)
            logger.scalar(f"{prefix}/collision_rate", collision_rate, step)
            if lap_times:
                logger.scalar(f"{prefix}/lap_time", float(np.mean(lap_times)), step)
            best = max(results, key=lambda r: r.progress)
            path = np.column_stack([best.trajectory, best.speeds])  # coloured by speed
            image = render_topdown(env.track, None, trajectory=path)
            logger.image(f"{prefix}/trajectory", image, step)
            if k == 0:
                summary = {
                    "progress": progress,
                    "collision_rate": collision_rate,
                    "lap_time": float(np.mean(lap_times)) if lap_times else float("nan"),
                    # a collision ends the episode, so every completed lap was collision-free
                    "laps_without_collision": sum(r.laps for r in results),
                }
        return summary
