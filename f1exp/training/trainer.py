"""The training loop over any learner (f1exp/learners/protocol.py): act in N envs with one
batched learner call, give it the steps, run the updates its schedule says are due, log,
evaluate, checkpoint. `resume=RUN_DIR` continues a run (its step counter, replay, optimiser and
TensorBoard curves) from RUN_DIR/checkpoint.pt.
"""

from __future__ import annotations

import logging
import os
import random
import time
from pathlib import Path

import numpy as np
from hydra.core.hydra_config import HydraConfig
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf

from f1exp.config import PARALLEL_JOBS, cores
from f1exp.run_record import Outcome

log = logging.getLogger(__name__)


def configure_torch(cfg: DictConfig):
    """Choose the device and thread count before torch builds its thread pools."""
    import torch

    from f1exp.envs.vector import torch_threads_beside_workers

    threads = cfg.trainer.torch_threads
    if threads == "auto":
        threads = cores_per_job()  # jobs side by side share the cores
        if cfg.trainer.workers == "process":  # the workers step while torch updates
            threads = torch_threads_beside_workers(threads, int(cfg.trainer.num_envs))
    torch.set_num_threads(max(1, int(threads)))
    log.info("torch threads: %d", torch.get_num_threads())
    device = cfg.device
    if device == "auto":
        device = "cuda" if torch.cuda.is_available() else "cpu"
    return torch.device(device)


def cores_per_job() -> int:
    """The cores this job may take: all of this process's, divided among the sweep's jobs that
    run side by side here (joblib: n_jobs; submitit_local: all of them; Ray: what each task
    reserves)."""
    if not HydraConfig.initialized():
        return cores()
    launcher = HydraConfig.get().launcher
    target = str(launcher.get("_target_", ""))
    if target.endswith("JoblibLauncher"):
        n = int(launcher.n_jobs)
        return cores() // (cores() if n < 1 else min(n, cores()))
    if target.endswith("RayLauncher"):
        return int(launcher.ray.remote.get("num_cpus") or 1)
    if os.environ.get(PARALLEL_JOBS):
        return cores() // min(int(os.environ[PARALLEL_JOBS]), cores())
    return cores()


def train(cfg: DictConfig, run_dir: Path) -> dict:
    from f1exp.training.checkpoint import load_run

    saved = None
    if cfg.resume is not None:  # its config decides, torch's threads included
        saved = load_run(Path(cfg.resume))
        cfg = resumed_config(cfg, OmegaConf.create(saved["config"]))
    device = configure_torch(cfg)
    import torch

    from f1exp.agents.build import make_policy, policy_context
    from f1exp.envs.vector import make_vector_env
    from f1exp.evaluation.record import better
    from f1exp.learners.protocol import build_learner
    from f1exp.training.checkpoint import (
        Counters,
        init_weights,
        restore_run,
        save_best,
        save_run,
    )
    from f1exp.training.collector import Collector
    from f1exp.training.periodic_eval import PeriodicEvaluator
    from f1exp.training.schedule import Every, EveryMinutes
    from f1exp.training.sim_mix import env_configs
    from f1exp.training.stop import RunStopped, StopOnSignal

    t = cfg.trainer
    budget = None if t.minutes is None else 60.0 * float(t.minutes)
    if budget is not None and budget <= 0:
        raise ValueError(f"trainer.minutes must be > 0 (or null: steps only), got {t.minutes}")
    # numpy randomness is drawn from explicit Generators (envs, replay, prefill), seeded there.
    random.seed(int(cfg.seed))
    torch.manual_seed(int(cfg.seed))

    train_env_cfg = cfg.copy()
    train_env_cfg.env.start.mode = t.start_mode
    envs = make_vector_env(
        train_env_cfg,
        int(t.num_envs),
        str(t.workers),
        configs=env_configs(train_env_cfg, int(t.num_envs)),  # trainer.sims
    )
    obs_space = envs.single_observation_space
    learner = build_learner(cfg, obs_space, envs.single_action_space, device)
    log.info(learner.summary())

    counters = Counters()
    origin = None  # init_from: the weights this run started from
    if saved is not None:
        counters = restore_run(saved, learner)
        log.info(
            "resumed %s at env step %d (%d updates)", cfg.resume, counters.step, counters.updates
        )
    elif cfg.init_from is not None:
        origin = init_weights(Path(cfg.init_from), cfg, learner)
        log.info(
            "initialised from %s (trained %d env steps, %d updates); %s",
            origin["path"],
            origin["env_steps"],
            origin["updates"],
            f"optimiser {'from it' if origin['optimizer'] else 'fresh'}, "
            f"replay {'from it' if origin['replay'] else 'fresh'}",
        )
    texts = learner.start()  # after a resume: a choice the checkpoint kept (logged)

    logger = instantiate(cfg.logger)(
        run_dir=run_dir, total_steps=int(t.steps), start_step=counters.step
    )
    logger.config(cfg)
    for tag, text in texts.items():
        logger.text(tag, text, counters.step)
    hparams = {**hyperparameters(cfg), **learner.hparams()}
    prefill = policy_context(cfg, obs_space, rng=np.random.default_rng(int(cfg.seed)))
    # an on-policy learner acts from the first step: it cannot learn from another's actions
    prefill_steps = int(t.prefill_steps) if learner.learns_off_policy else 0
    collector = Collector(
        envs,
        learner,
        lambda: make_policy(cfg.prefill, prefill),
        seed=int(cfg.seed) + counters.step,
    )
    evaluator = PeriodicEvaluator(cfg, learner, run_dir)
    log_due = Every(int(t.log_every), counters.step)
    eval_due = Every(int(t.eval_every), counters.step)
    checkpoint_due = Every(int(t.checkpoint_every), counters.step)
    checkpoint_timer = EveryMinutes(t.checkpoint_minutes)
    best = None  # the best evaluation so far: its learner's weights are best.pt

    def checkpoint() -> None:
        counters.seconds = training_seconds()
        save_run(run_dir / "checkpoint.pt", cfg, learner, counters)
        checkpoint_timer.last = checkpoint_timer.clock()

    def evaluate(step: int) -> dict:
        nonlocal best
        summary = evaluator(step, logger)
        # the curves against wall-clock (comparisons at equal training time, f1exp-report)
        logger.scalar("eval/minutes", training_seconds() / 60, step)
        if better(summary, best):
            best = summary
            counters.seconds = training_seconds()  # best.pt's own time, not the last checkpoint's
            save_best(run_dir / "best.pt", cfg, learner, counters, summary)
        return summary

    first_lap_step = None
    final = {}
    started, seconds_before = time.time(), counters.seconds

    def training_seconds() -> float:  # over every session of the run
        return seconds_before + time.time() - started

    def out_of_time() -> bool:  # trainer.minutes: a wall-clock budget beside trainer.steps
        return budget is not None and training_seconds() >= budget

    # finish the step, checkpoint, stop
    with StopOnSignal(list(t.stop_signals), float(t.second_ctrl_c_after)) as stop:
        try:
            while counters.step < int(t.steps) and not stop and not out_of_time():
                explore = counters.step >= prefill_steps
                collector.send(use_agent=explore)  # worker envs step during the updates below
                counters.step += int(t.num_envs)
                step = counters.step
                done = learner.update(step)
                for metrics in done.metrics:
                    logger.accumulate(metrics)
                counters.updates += done.count
                for ep in collector.receive():
                    counters.episodes += 1
                    logger.scalar("episode/return", ep.reward, step)
                    logger.scalar("episode/length", ep.steps, step)
                    logger.scalar("episode/progress", ep.progress, step)
                    for lap_time in ep.lap_times:
                        logger.scalar("episode/lap_time", lap_time, step)
                    for name, value in ep.domain.items():  # randomize=...: the episode's car
                        logger.scalar(f"domain/{name}", value, step)
                    logger.progress(step, progress=f"{ep.progress:.2f}")
                logger.progress(step)  # every env step: tqdm redraws at most every bar_seconds
                if log_due(step):
                    logger.write_means(step)
                    logger.rates(step, counters.updates)
                    if budget is not None:  # the bar's total is the steps: show the clock too
                        clock = f"{training_seconds() / 60:.1f}/{t.minutes:g}"
                        logger.progress(step, minutes=clock)
                if eval_due(step):
                    final = evaluate(step)
                    if first_lap_step is None and final["total_laps"] > 0:
                        first_lap_step = step
                        minutes = training_seconds() / 60
                        log.info(
                            "first collision-free eval lap at step %d (%.1f min)", step, minutes
                        )
                        logger.scalar("eval/first_lap_minutes", minutes, step)
                if checkpoint_due(step) | checkpoint_timer():
                    checkpoint()
            if stop:  # the step under way is done: keep everything up to it
                checkpoint()
                logger.hparams(hparams, {k: v for k, v in final.items() if v is not None})
                raise RunStopped(
                    f"stopped by {stop.name} at env step {counters.step}: checkpoint written; "
                    f"continue with resume={run_dir}",
                    stop.signum,
                    stop.handover(),
                )
            final = evaluate(counters.step)
            checkpoint()
            logger.hparams(hparams, {k: v for k, v in final.items() if v is not None})
        finally:
            logger.close()
            envs.close()
    ended_by = "steps" if counters.step >= int(t.steps) else "minutes"
    log.info(
        "done: %d env steps, %d updates, %d episodes, %.1f training minutes (%s budget) -> %s",
        counters.step,
        counters.updates,
        counters.episodes,
        counters.seconds / 60,
        ended_by,
        run_dir,
    )
    return {
        "step": counters.step,
        "updates": counters.updates,
        "minutes": round(counters.seconds / 60, 2),
        "ended_by": ended_by,  # which budget ran out: trainer.steps or trainer.minutes
        "first_lap_step": first_lap_step,
        **final,
        **learner.record(),  # run.json: e.g. DreamerV3's compute dtype, what auto chose
        **({"init_from": origin} if origin else {}),
    }


def train_objective(cfg: DictConfig, run_dir: Path) -> Outcome:
    """train(), with the figure trainer.objective names (for Hydra's sweepers)."""
    from f1exp.evaluation.record import OBJECTIVES, objective

    if cfg.trainer.objective not in OBJECTIVES:  # known now, not after hours of training
        raise ValueError(
            f"trainer.objective must be one of {OBJECTIVES}, got {cfg.trainer.objective!r}"
        )
    result = train(cfg, run_dir)
    value = objective(result, str(cfg.trainer.objective), cfg.eval.time_limit)
    return Outcome(value, {"objective_name": str(cfg.trainer.objective), **result})


# What a resumed run may change from the command line: how far it goes and how the machine runs
# it (threads, device, torch.compile: the same maths; the compute dtype: the same maths to its
# precision, e.g. auto for a run moved to a CPU without bfloat16); everything else is the run's
# own config.
RESUME_OVERRIDES = (
    "trainer.steps",
    "trainer.minutes",
    "trainer.torch_threads",
    "trainer.second_ctrl_c_after",
    "device",
    "agent.compile",
    "agent.compile_after",
    "agent.compile_mlps",
    "agent.compute_dtype",
    "agent.compute_world_model",
    "agent.rssm.batched_weight_grad",
)


def resumed_config(cfg: DictConfig, saved_cfg: DictConfig) -> DictConfig:
    """A resumed run continues with the config it was trained with; of the command line's
    overrides only RESUME_OVERRIDES apply, the others are ignored, loudly."""
    overrides = HydraConfig.get().overrides.task if HydraConfig.initialized() else []
    original = _original_overrides(Path(cfg.resume))  # a requeued job repeats them: no news
    applied = [o for o in overrides if o.split("=", 1)[0] in RESUME_OVERRIDES]
    ignored = [
        o
        for o in overrides
        if o not in applied and not o.startswith(("resume=", "hydra.")) and o not in original
    ]
    if ignored:
        log.warning("resume: using the run's saved config; ignoring overrides %s", ignored)
    for o in applied:
        key = o.split("=", 1)[0]
        OmegaConf.update(saved_cfg, key, OmegaConf.select(cfg, key), merge=False)
    saved_cfg.resume = cfg.resume
    added = fill_new_settings(saved_cfg, _composed_as_started(original, cfg))
    if added:
        log.warning("resume: the run predates %s; using today's defaults for them", added)
    return saved_cfg


def _composed_as_started(original: list[str], cfg: DictConfig) -> DictConfig:
    """The config today's code composes from the run's original command line."""
    from f1exp.config import compose

    try:
        return compose([o for o in original if not o.startswith("hydra.")])
    except Exception as e:  # noqa: BLE001 - a preset since renamed: fall back to this command's
        log.warning("resume: cannot compose the run's original command line (%s)", e)
        return cfg


def fill_new_settings(saved: DictConfig, current: DictConfig, prefix: str = "") -> list[str]:
    """Copy into `saved` every key of `current` it lacks (settings added since the run began,
    at their defaults), recursing into the nodes both have; returns the keys copied."""
    added = []
    for key in current.keys():
        node, path = current._get_node(key), f"{prefix}{key}"
        if key not in saved:
            saved[key] = node
            added.append(path)
        elif OmegaConf.is_dict(saved._get_node(key)) and OmegaConf.is_dict(node):
            added += fill_new_settings(saved._get_node(key), node, f"{path}.")
    return added


def _original_overrides(run_dir: Path) -> list[str]:
    """The command line the run was started with (its .hydra record, which resumes keep)."""
    path = run_dir / ".hydra" / "overrides.yaml"
    return list(OmegaConf.load(path)) if path.is_file() else []


def hyperparameters(cfg: DictConfig) -> dict:
    """The group choices (agent=..., encoder=...) and the seed of this run; the learner adds its
    own main numbers (learner.hparams())."""
    choices = HydraConfig.get().runtime.choices if HydraConfig.initialized() else {}
    groups = ("agent", "track", "sim", "reward", "model", "encoder")
    out = {g: str(choices.get(g)) for g in groups}
    out.update(seed=int(cfg.seed))
    return out
