"""Stopping a run cleanly on a signal: SIGINT (Ctrl-C), SIGTERM (what SLURM and `docker stop`
send), SIGUSR2 (what submitit has SLURM send before a time-out or on preemption).

The first signal asks the trainer to stop: it finishes the update under way, writes the
checkpoint and the TensorBoard hparams, and raises RunStopped (one line, exit 128 + signal).
If something else had a handler for that signal before the run (submitit's, which requeues the
job), RunStopped carries it as `handover`, to be called once the checkpoint is safe. A second
Ctrl-C stops at once (KeyboardInterrupt), for a run that is stuck.
"""

from __future__ import annotations

import signal
from collections.abc import Callable, Sequence
from types import FrameType


class RunStopped(Exception):
    """The run stopped on a signal after writing its checkpoint."""

    def __init__(self, message: str, signum: int, handover: Callable[[], None] | None = None):
        super().__init__(message)
        self.exit_code = 128 + signum
        self.handover = handover


class StopOnSignal:
    """Within the block, the given signals set `signum` instead of acting at once."""

    def __init__(self, signals: Sequence[str] = ("SIGINT", "SIGTERM")) -> None:
        unknown = [s for s in signals if not hasattr(signal, str(s))]
        if unknown:
            raise ValueError(f"trainer.stop_signals: no such signal(s) {unknown}")
        self.signals = [getattr(signal, str(s)) for s in signals]
        self.signum: int | None = None
        self._previous = {}

    def __bool__(self) -> bool:
        return self.signum is not None

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        if self.signum is not None and signum == signal.SIGINT:
            raise KeyboardInterrupt  # the second Ctrl-C: now
        self.signum = signum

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
