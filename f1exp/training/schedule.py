"""When the trainer logs, evaluates and checkpoints: every `period` env steps, or minutes."""

from __future__ import annotations

import time


class Every:
    """Due once per `period` env steps, counted from the step it starts at (a resumed run
    keeps its rhythm relative to where it resumed). `period` <= 0 is never due."""

    def __init__(self, period: int, start: int = 0) -> None:
        self.period = int(period)
        self.next = int(start) + self.period

    def __call__(self, step: int) -> bool:
        """True if `step` reached the next due point; moves that point one period on."""
        if self.period <= 0 or step < self.next:
            return False
        self.next += self.period
        return True


class EveryMinutes:
    """Due once per `minutes` of wall-clock time since the last time it was due; None: never."""

    def __init__(self, minutes: float | None, clock=time.monotonic) -> None:
        self.seconds = None if minutes is None else 60.0 * float(minutes)
        self.clock = clock
        self.last = clock()

    def __call__(self) -> bool:
        if self.seconds is None or self.clock() - self.last < self.seconds:
            return False
        self.last = self.clock()
        return True
