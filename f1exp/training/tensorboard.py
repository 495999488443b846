"""TensorBoard scalars/images/text under the run directory, and the console progress bar.

The x-axis of every curve is the env step. On resume the writer purges events past the
checkpoint's step, so a killed-and-resumed run draws one continuous curve.
"""

from __future__ import annotations

import io
import time
from collections import defaultdict
from pathlib import Path

import numpy as np
from omegaconf import DictConfig, OmegaConf


class TensorBoardLogger:
    """`logger=tensorboard` (conf/logger/tensorboard.yaml): events under run_dir / dir."""

    def __init__(
        self,
        run_dir: Path,
        total_steps: int,
        dir: str,
        flush_secs: int,
        start_step: int = 0,
        bar_seconds: float = 1.0,
    ):
        from torch.utils.tensorboard import SummaryWriter
        from tqdm import tqdm

        self.writer = SummaryWriter(
            str(Path(run_dir) / dir),
            # a resumed run drops what its killed predecessor logged after the checkpoint, and
            # keeps every point up to and including the checkpoint's step
            purge_step=start_step + 1 if start_step > 0 else None,
            flush_secs=int(flush_secs),
        )
        # redrawn at most every bar_seconds however often the trainer moves it: moving it every
        # env step costs an integer add and a clock read
        self.bar = tqdm(
            total=total_steps,
            initial=start_step,
            unit="step",
            dynamic_ncols=True,
            mininterval=float(bar_seconds),
        )
        self._means: dict[str, list[float]] = defaultdict(list)
        self._postfix: dict[str, str] = {}
        self._rate_step, self._rate_time, self._rate_updates = start_step, time.time(), 0

    def config(self, cfg: DictConfig) -> None:
        text = OmegaConf.to_yaml(cfg, resolve=True)
        self.writer.add_text("config", "```\n" + text + "\n```", 0)

    def text(self, tag: str, text: str, step: int) -> None:
        self.writer.add_text(tag, text, step)

    def hparams(self, hparams: dict[str, float | int | str], final: dict[str, float]) -> None:
        """The run's main settings beside its final evaluation (TensorBoard's HParams tab)."""
        self.writer.add_hparams(hparams, {f"hparam/{k}": v for k, v in final.items()}, run_name=".")

    def scalar(self, tag: str, value: float, step: int) -> None:
        self.writer.add_scalar(tag, float(value), step)

    def accumulate(self, metrics: dict[str, float]) -> None:
        """Collect per-update metrics; `write_means` logs their averages."""
        for k, v in metrics.items():
            self._means[k].append(float(v))

    def write_means(self, step: int) -> None:
        for k, values in self._means.items():
            self.writer.add_scalar(k, float(np.mean(values)), step)
        self._means.clear()

    def rates(self, step: int, updates: int) -> tuple[float, float]:
        """env steps/s and updates/s since the last call; logged as perf/*."""
        now = time.time()
        dt = max(now - self._rate_time, 1e-9)
        sps = (step - self._rate_step) / dt
        ups = (updates - self._rate_updates) / dt
        self.scalar("perf/env_steps_per_s", sps, step)
        self.scalar("perf/updates_per_s", ups, step)
        self._rate_step, self._rate_time, self._rate_updates = step, now, updates
        self._postfix["upd/s"] = f"{ups:.2f}"
        self.bar.set_postfix(self._postfix, refresh=False)  # shown at the bar's next redraw
        return sps, ups

    def image(self, tag: str, image_hwc: np.ndarray, step: int) -> None:
        self.writer.add_image(tag, image_hwc, step, dataformats="HWC")

    def gif(self, tag: str, gif: bytes, step: int) -> None:
        """An animated GIF as an image summary (TensorBoard's images tab plays it). This is what
        add_video writes; add_video itself needs moviepy to encode, which f1exp does not ship."""
        from PIL import Image
        from tensorboard.compat.proto.summary_pb2 import Summary

        width, height = Image.open(io.BytesIO(gif)).size
        image = Summary.Image(height=height, width=width, colorspace=3, encoded_image_string=gif)
        summary = Summary(value=[Summary.Value(tag=tag, image=image)])
        self.writer.file_writer.add_summary(summary, step)

    def progress(self, step: int, **postfix: str) -> None:
        """Move the bar to `step` (called every env step); tqdm redraws it when mininterval
        has passed, with the latest postfix."""
        if postfix:
            self._postfix.update(postfix)
            self.bar.set_postfix(self._postfix, refresh=False)
        self.bar.update(step - self.bar.n)

    def close(self) -> None:
        self.writer.flush()
        self.writer.close()
        self.bar.close()
