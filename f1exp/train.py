"""`f1exp-train [overrides]`: train a DreamerV3 agent to race, as configured in conf/.

One linear loop: act in N envs with one batched policy call, store the steps, run as many
updates as the train ratio says, log, evaluate, checkpoint. `resume=RUN_DIR` continues a run
(its step counter, replay, optimiser and TensorBoard curves) from RUN_DIR/checkpoint.pt.
"""

from __future__ import annotations

import logging
import random
import sys
import time
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from f1exp.config import CONF_DIR, set_search_root

log = logging.getLogger(__name__)


def configure_torch(cfg: DictConfig):
    """Choose the device and thread count before torch builds its thread pools."""
    import torch

    threads = cfg.trainer.torch_threads
    if threads == "auto":
        import os

        from f1exp.vector import torch_threads_beside_workers

        threads = len(os.sched_getaffinity(0))
        if cfg.trainer.workers == "process":  # the workers step while torch updates
            threads = torch_threads_beside_workers(threads, int(cfg.trainer.num_envs))
    torch.set_num_threads(int(threads))
    device = cfg.device
    if device == "auto":
        device = "cuda" if torch.cuda.is_available() else "cpu"
    return torch, torch.device(device)


def train(cfg: DictConfig, run_dir: Path) -> dict:
    torch, device = configure_torch(cfg)
    from f1exp.checkpoint import load_checkpoint, save_checkpoint
    from f1exp.collect import Collector, prefill_policy
    from f1exp.dreamer import Ratio, Replay, build_agent, parameter_counts
    from f1exp.logging import Logger
    from f1exp.periodic_eval import PeriodicEvaluator
    from f1exp.vector import make_vector_env

    saved = None
    if cfg.resume is not None:
        saved = load_checkpoint(Path(cfg.resume) / "checkpoint.pt")
        cfg = resumed_config(cfg, OmegaConf.create(saved["config"]))
    t = cfg.trainer
    seed_everything(int(cfg.seed))

    train_env_cfg = cfg.copy()
    train_env_cfg.env.start.mode = t.start_mode
    envs = make_vector_env(train_env_cfg, int(t.num_envs), str(t.workers))
    obs_space = envs.single_observation_space
    act_space = envs.single_action_space
    agent = build_agent(cfg, obs_space, act_space, device)
    replay = Replay.from_config(cfg.agent.replay, obs_space, act_space, int(t.num_envs))
    ratio = Ratio(float(t.train_ratio), int(cfg.agent.replay.batch * cfg.agent.replay.length))
    counts = parameter_counts(agent)
    log.info("parameters: %s (total %.2f M)", counts, sum(counts.values()) / 1e6)

    step, updates, episodes = 0, 0, 0
    if saved is not None:
        agent.load_state_dict(saved["agent"])
        replay.load_state_dict(saved["replay"])
        step, updates, episodes = (saved["counters"][k] for k in ("step", "updates", "episodes"))
        ratio.load_state_dict(saved["counters"]["ratio"])
        restore_rng(saved["rng"])
        log.info("resumed %s at env step %d (%d updates)", cfg.resume, step, updates)

    logger = Logger(run_dir, cfg, total_steps=int(t.steps), start_step=step)
    logger.config(cfg)
    collector = Collector(
        envs, agent, replay, device, prefill_policy(cfg, obs_space), seed=int(cfg.seed) + step
    )
    evaluator = PeriodicEvaluator(cfg, agent, device, run_dir)
    ckpt_path = run_dir / "checkpoint.pt"

    def checkpoint() -> None:
        save_checkpoint(
            ckpt_path,
            {
                "config": OmegaConf.to_container(cfg, resolve=True),
                "agent": agent.state_dict(),
                "replay": replay.state_dict(),
                "counters": {
                    "step": step,
                    "updates": updates,
                    "episodes": episodes,
                    "ratio": ratio.state_dict(),
                },
                "rng": rng_state(),
            },
        )

    next_log = step + int(t.log_every)
    next_eval = step + int(t.eval_every)
    next_ckpt = step + int(t.checkpoint_every)
    first_lap_step = None
    final = {}
    started = time.time()
    try:
        while step < int(t.steps):
            explore = step >= int(t.prefill.steps)
            collector.send(use_agent=explore)  # worker envs step during the updates below
            step += int(t.num_envs)
            if len(replay) >= int(t.train_after):
                for _ in range(ratio(step)):
                    batch = replay.sample(device)
                    logger.accumulate(agent.train_step(batch))
                    updates += 1
            finished = collector.receive()
            for ep in finished:
                episodes += 1
                logger.scalar("episode/return", ep["return"], step)
                logger.scalar("episode/length", ep["length"], step)
                logger.scalar("episode/progress", ep["progress"], step)
                for lap_time in ep["lap_times"]:
                    logger.scalar("episode/lap_time", lap_time, step)
                logger.progress(step, progress=f"{ep['progress']:.2f}")

            if step >= next_log:
                logger.write_means(step)
                logger.rates(step, updates)
                logger.progress(step)
                next_log += int(t.log_every)
            if step >= next_eval:
                final = evaluator(step, logger)
                if first_lap_step is None and final.get("laps_without_collision", 0) > 0:
                    first_lap_step = step
                    minutes = (time.time() - started) / 60
                    log.info("first collision-free eval lap at step %d (%.1f min)", step, minutes)
                    logger.scalar("eval/first_lap_minutes", minutes, step)
                next_eval += int(t.eval_every)
            if step >= next_ckpt:
                checkpoint()
                next_ckpt += int(t.checkpoint_every)
        final = evaluator(step, logger)
        checkpoint()
        logger.hparams(hyperparameters(cfg), final)
    finally:
        logger.close()
        envs.close()
    log.info("done: %d env steps, %d updates, %d episodes -> %s", step, updates, episodes, run_dir)
    return {"step": step, "updates": updates, "first_lap_step": first_lap_step, **final}


def resumed_config(cfg: DictConfig, saved_cfg: DictConfig) -> DictConfig:
    """A resumed run continues with the config it was trained with; of the command line's
    overrides only trainer.steps (how far to go) applies, the others are ignored, loudly."""
    overrides = HydraConfig.get().overrides.task if HydraConfig.initialized() else []
    ignored = [o for o in overrides if not o.startswith(("resume=", "trainer.steps=", "hydra."))]
    if ignored:
        log.warning("resume: using the run's saved config; ignoring overrides %s", ignored)
    if any(o.startswith("trainer.steps=") for o in overrides):
        saved_cfg.trainer.steps = cfg.trainer.steps
    saved_cfg.resume = cfg.resume
    return saved_cfg


def hyperparameters(cfg: DictConfig) -> dict:
    """The group choices (encoder=..., model=...) and main numbers of this run."""
    choices = HydraConfig.get().runtime.choices if HydraConfig.initialized() else {}
    out = {g: str(choices.get(g)) for g in ("track", "sim", "reward", "model", "encoder")}
    out.update(train_ratio=float(cfg.trainer.train_ratio), seed=int(cfg.seed))
    return out


def seed_everything(seed: int) -> None:
    import torch

    # numpy randomness is drawn from explicit Generators (envs, replay, prefill), seeded there.
    random.seed(seed)
    torch.manual_seed(seed)


def rng_state() -> dict:
    import torch

    return {
        "python": random.getstate(),
        "torch": torch.get_rng_state(),
    }


def restore_rng(state: dict) -> None:
    import torch

    random.setstate(state["python"])
    torch.set_rng_state(state["torch"])


@hydra.main(config_path=str(CONF_DIR), config_name="config", version_base=None)
def _main(cfg: DictConfig) -> None:
    train(cfg, Path(HydraConfig.get().runtime.output_dir))


def main() -> None:
    set_search_root()
    # A resumed run keeps writing into its own directory (checkpoint, TensorBoard curves).
    resume = [a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("resume=")]
    if resume and not any(a.startswith("hydra.run.dir=") for a in sys.argv):
        sys.argv.append(f"hydra.run.dir={resume[-1]}")
    _main()


if __name__ == "__main__":
    main()
