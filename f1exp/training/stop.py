"""Stopping a run cleanly on a signal: SIGINT (Ctrl-C), SIGTERM (what SLURM and `docker stop`
send), SIGUSR2 (what submitit has SLURM send before a time-out or on preemption).

The first signal asks the trainer to stop: it finishes the update under way, writes the
checkpoint and the TensorBoard hparams, and raises RunStopped (one line, exit 128 + signal).
If something else had a handler for that signal before the run (submitit's, which requeues the
job), RunStopped carries it as `handover`, to be called once the checkpoint is safe. A second
Ctrl-C stops at once (KeyboardInterrupt), for a run that is stuck, if it comes at least
`repeat_after` seconds after the first: one Ctrl-C in a terminal reaches a run under `uv run`
twice within milliseconds (the terminal signals the whole foreground process group, python
included, and uv forwards its own copy), and that pair must still checkpoint.
"""

from __future__ import annotations

import signal
import time
from collections.abc import Callable, Sequence
from types import FrameType


class RunStopped(Exception):
    """The run stopped on a signal after writing its checkpoint."""

    def __init__(self, message: str, signum: int, handover: Callable[[], None] | None = None):
        super().__init__(message)
        self.exit_code = 128 + signum
        self.handover = handover


class StopOnSignal:
    """Within the block, the given signals set `signum` instead of acting at once; a SIGINT
    `repeat_after` s or more after the first signal raises KeyboardInterrupt (the trainer passes
    trainer.second_ctrl_c_after)."""

    def __init__(
        self, signals: Sequence[str] = ("SIGINT", "SIGTERM"), repeat_after: float = 0.0
    ) -> None:
        unknown = [s for s in signals if not hasattr(signal, str(s))]
        if unknown:
            raise ValueError(f"trainer.stop_signals: no such signal(s) {unknown}")
        if not repeat_after >= 0:
            raise ValueError(f"trainer.second_ctrl_c_after must be >= 0 s, got {repeat_after}")
        self.signals = [getattr(signal, str(s)) for s in signals]
        self.repeat_after = float(repeat_after)
        self.signum: int | None = None
        self._since = 0.0  # time.monotonic() of the first signal
        self._previous = {}

    def __bool__(self) -> bool:
        return self.signum is not None

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        if self.signum is None:
            self.signum, self._since = signum, time.monotonic()
        elif signum == signal.SIGINT and time.monotonic() - self._since >= self.repeat_after:
            raise KeyboardInterrupt  # a second Ctrl-C: now

    def __enter__(self) -> StopOnSignal:
        for s in self.signals:
            try:
                self._previous[s] = signal.signal(s, self._handle)
            except ValueError:  # not the main thread: signals stay as they are
                pass
        return self

    def __exit__(self, *exc) -> None:
        for s, handler in self._previous.items():
            signal.signal(s, handler)

    @property
    def name(self) -> str:
        return signal.Signals(self.signum).name if self.signum is not None else ""

    def handover(self) -> Callable[[], None] | None:
        """The handler the caught signal had before this block, as a call, if it was a
        program's own (not the default action, ignoring, or Python's KeyboardInterrupt)."""
        previous = self._previous.get(self.signum)
        if not callable(previous) or previous is signal.default_int_handler:
            return None
        signum = self.signum
        return lambda: previous(signum, None)
