"""The console bar follows the env step, not the log points: moved every step, redrawn at most
every bar_seconds (conf/logger/tensorboard.yaml)."""

from pathlib import Path

from omegaconf import OmegaConf

from f1exp.training.tensorboard import TensorBoardLogger

REPO_LOGGER = Path(__file__).resolve().parents[2] / "conf" / "logger" / "tensorboard.yaml"


def test_the_bar_is_at_every_step_between_log_points_and_at_the_last_one(tmp_path):
    log_every, steps = 100, 250  # the trainer's log points: 100, 200; the run ends at 250
    logger = TensorBoardLogger(tmp_path, total_steps=steps, dir="tb", flush_secs=1)
    seen = []
    for step in range(1, steps + 1):
        logger.progress(step)  # what the trainer's loop does after every env step
        if step % log_every == 0:
            logger.rates(step, updates=step // 2)
        seen.append(logger.bar.n)
    assert seen == list(range(1, steps + 1))  # 178 reads 178, not 100
    assert logger.bar.n == steps
    logger.close()


def test_a_resumed_bar_starts_at_the_checkpoint_and_keeps_the_postfix(tmp_path):
    logger = TensorBoardLogger(tmp_path, total_steps=50, dir="tb", flush_secs=1, start_step=20)
    logger.progress(21, progress="0.40")
    logger.progress(22)
    assert logger.bar.n == 22 and "progress=0.40" in str(logger.bar)
    logger.close()


def test_the_redraw_interval_is_a_config_key(tmp_path):
    cfg = OmegaConf.load(REPO_LOGGER)
    logger = TensorBoardLogger(
        tmp_path, total_steps=5, dir="tb", flush_secs=1, bar_seconds=cfg.bar_seconds
    )
    assert logger.bar.mininterval == cfg.bar_seconds == 1.0
    logger.close()
