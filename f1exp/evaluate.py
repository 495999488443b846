"""`f1exp-eval agent=ftg|dreamer [checkpoint=PATH] track=...`: evaluation episodes -> results.json.

Each episode starts as cfg.eval.start says (default: on the centerline at s = 0, facing along it)
and ends after cfg.eval.laps laps, a collision, or cfg.eval.time_limit seconds. The run directory
gets results.json ({"episodes": [...], "summary": {...}}) and one trajectory PNG per episode.
With eval.num_envs=N (eval.workers=process for one process each) N episodes run side by side.
"""

from __future__ import annotations

import json
import logging
import math
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from f1exp.config import CONF_DIR, set_search_root
from f1exp.drivers import build_policy
from f1exp.envs.factory import build_env, build_track
from f1exp.rollout import evaluation_config, run_episode, summarize
from f1exp.vector import make_vector_env
from f1exp.vector_rollout import run_vector_episodes

log = logging.getLogger(__name__)


def run_episodes(cfg: DictConfig) -> tuple[object, list]:
    """(track, EpisodeResults) of cfg.eval.episodes episodes, in one env or cfg.eval.num_envs."""
    count, num_envs = int(cfg.eval.episodes), int(cfg.eval.num_envs)
    if num_envs < 1:
        raise ValueError(f"eval.num_envs must be >= 1, got {num_envs}")
    if num_envs == 1:
        env = build_env(cfg)
        policy = build_policy(cfg, env.observation_space)
        episodes = [run_episode(env, policy, seed=int(cfg.seed) + k) for k in range(count)]
        env.close()
        return env.track, episodes
    if cfg.track.get("new_each_episode", False):
        raise ValueError(
            "eval.num_envs > 1 needs one track for all episodes: set track.new_each_episode=false"
        )
    envs = make_vector_env(cfg, num_envs, str(cfg.eval.workers))
    policies = [build_policy(cfg, envs.single_observation_space) for _ in range(num_envs)]
    per_env = math.ceil(count / num_envs)
    try:
        got = run_vector_episodes(envs, policies, per_env, seed=int(cfg.seed))
    finally:
        envs.close()
    # episode k is env k % num_envs's (k // num_envs)-th: the first num_envs match the sequential
    episodes = [got[k % num_envs][k // num_envs] for k in range(count)]
    return build_track(cfg.track), episodes


def evaluate(cfg: DictConfig, out_dir: Path) -> dict:
    cfg = evaluation_config(cfg)
    track, episodes = run_episodes(cfg)
    for k, result in enumerate(episodes):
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
                track,
                result.trajectory,
                result.speeds,
                out_dir / f"trajectory_{k}.png",
                title=f"{cfg.agent.name} on {track.name}: {result.laps} laps "
                f"{[round(t, 2) for t in result.lap_times]} s",
            )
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
