"""`f1exp-eval agent=ftg|dreamer [checkpoint=PATH] track=...`: evaluation episodes -> results.json.

Each episode starts as cfg.eval.start says (default: on the centerline at s = 0, facing along it)
and ends after cfg.eval.laps laps, a collision, or cfg.eval.time_limit seconds. The run directory
gets results.json ({"episodes": [...], "summary": {...}}) and one trajectory PNG per episode.
"""

from __future__ import annotations

import json
import logging
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from f1exp.config import CONF_DIR, set_search_root
from f1exp.drivers import build_policy
from f1exp.envs.factory import build_env
from f1exp.rollout import evaluation_config, run_episode, summarize

log = logging.getLogger(__name__)


def evaluate(cfg: DictConfig, out_dir: Path) -> dict:
    cfg = evaluation_config(cfg)
    env = build_env(cfg)
    policy = build_policy(cfg, env.observation_space)
    episodes = []
    for k in range(int(cfg.eval.episodes)):
        result = run_episode(env, policy, seed=int(cfg.seed) + k)
        episodes.append(result)
        log.info(
            "episode %d: laps %d, lap times %s, progress %.3f, collision %s, %d steps",
            k,
            result.laps,
            [round(t, 2) for t in result.lap_times],
            result.progress,
            result.collision,
            result.steps,
        )
        if cfg.eval.render_png:
            from f1exp.sim.render import save_trajectory_png

            save_trajectory_png(
                env.track,
                result.trajectory,
                result.speeds,
                out_dir / f"trajectory_{k}.png",
                title=f"{cfg.agent.name} on {env.track.name}: {result.laps} laps "
                f"{[round(t, 2) for t in result.lap_times]} s",
            )
    env.close()
    results = {"episodes": [e.to_json() for e in episodes], "summary": summarize(episodes)}
    (out_dir / "results.json").write_text(json.dumps(results, indent=2))
    log.info("summary: %s", results["summary"])
    log.info("wrote %s", out_dir / "results.json")
    return results


@hydra.main(config_path=str(CONF_DIR), config_name="config", version_base=None)
def _main(cfg: DictConfig) -> None:
    evaluate(cfg, Path(HydraConfig.get().runtime.output_dir))


def main() -> None:
    set_search_root()
    _main()


if __name__ == "__main__":
    main()
