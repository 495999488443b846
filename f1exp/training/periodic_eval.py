"""Evaluation during training: the learner's current policy (learner.policy()), deterministic,
on a configurable set of tracks.

`trainer.eval.tracks` names them: `train` (the training track), the name of any conf/track/
option (e.g. `oval`), `NAME@SEED` for a seeded option with track.seed=SEED (held-out procedural
tracks: `generator@2147483648`; training draws its per-episode seeds below 2**31), or `csv:PATH`
for a centerline file. Evaluation runs the nominal car and sensor (randomize=none): the figure
that selects best.pt must not depend on the episode's draw. With `trainer.sims` every track is
driven on every simulator of the list (once each, however often it is listed), logged as
`eval_TRACK@SIM/*` past the first.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from omegaconf import DictConfig

from f1exp.config import compose
from f1exp.envs.factory import build_env
from f1exp.evaluation import evaluation_config, run_episode, summarize
from f1exp.evaluation.video import gif_recorder
from f1exp.training.sim_mix import sim_names, with_sim


def track_config(name: str, cfg: DictConfig) -> DictConfig:
    """The track node `name` stands for (composed as `track=...` would be on the command line)."""
    if name == "train":
        return cfg.track
    if name.startswith("csv:"):
        return compose(["track=csv", f"track.path={name[len('csv:') :]}"]).track
    option, _, seed = name.partition("@")
    try:
        seeded = [f"track.seed={int(seed)}"] if seed else []
    except ValueError:
        raise ValueError(
            f"trainer.eval.tracks: {name!r}: the seed after '@' must be an integer"
        ) from None
    try:
        return compose([f"track={option}", *seeded]).track
    except Exception as err:  # Hydra's MissingConfigException lists the options
        raise ValueError(f"trainer.eval.tracks: {name!r} is not a track option: {err}") from err


class PeriodicEvaluator:
    def __init__(self, cfg: DictConfig, learner, run_dir: Path) -> None:
        ev = cfg.trainer.eval
        base = evaluation_config(cfg)
        base.eval.laps = int(ev.laps)
        base.env.max_laps = int(ev.laps)
        self.envs = {}
        self.video = bool(ev.video)  # the first track's episodes as GIFs (in memory)
        sims = list(dict.fromkeys(sim_names(cfg)))  # a name listed twice is driven once
        for name in ev.tracks:
            c = base.copy()
            c.track = track_config(str(name), cfg)
            c.env.new_track_each_episode = False
            c.randomize = compose(["randomize=none"]).randomize
            for k, sim in enumerate(sims or [None]):
                video = self.video and not self.envs
                ck = c if sim is None else with_sim(c, sim)
                env = build_env(ck, render_mode="rgb_array" if video else None)
                key = str(name) if k == 0 else f"{name}@{sim}"
                self.envs[key] = gif_recorder(env, cfg.eval) if video else env
        self.learner = learner
        self.episodes = int(ev.episodes)
        self.seed = int(cfg.seed)
        self.run_dir = run_dir

    def __call__(self, step: int, logger) -> dict:
        """Run the episodes, log eval/* (the first track untagged, the others by name, and
        with several tracks eval_all/* over all of them); returns the summary
        (f1exp.evaluation.summarize) of the first track, or of all tracks' episodes together
        when there are several (what selects best.pt)."""
        from f1exp.sim.render import render_topdown

        every, first = [], {}
        policy = self.learner.policy()  # the networks as they are now
        for k, (name, env) in enumerate(self.envs.items()):
            results = [run_episode(env, policy, seed=self.seed + i) for i in range(self.episodes)]
            every += results
            summary = summarize(results)
            self._log("eval" if k == 0 else f"eval_{name}", summary, step, logger)
            best = max(results, key=lambda r: r.progress)
            path = np.column_stack([best.trajectory, best.speeds])  # coloured by speed
            image = render_topdown(env.unwrapped.track, None, trajectory=path)
            logger.image(f"{'eval' if k == 0 else f'eval_{name}'}/trajectory", image, step)
            if k == 0 and self.video:  # one GIF per episode, in order
                logger.gif("eval/video", env.gifs[results.index(best)], step)
                env.gifs.clear()
            if k == 0:
                first = summary
        if len(self.envs) == 1:
            return first
        pooled = summarize(every)
        self._log("eval_all", pooled, step, logger)
        return pooled

    @staticmethod
    def _log(prefix: str, summary: dict, step: int, logger) -> None:
        logger.scalar(f"{prefix}/progress", summary["mean_progress"], step)
        logger.scalar(f"{prefix}/collision_rate", summary["collision_rate"], step)
        logger.scalar(f"{prefix}/car_contact_rate", summary["car_contact_rate"], step)
        if summary["mean_lap_time"] is not None:
            logger.scalar(f"{prefix}/lap_time", summary["mean_lap_time"], step)
