"""When the trainer logs, evaluates and checkpoints: every `period` env steps."""

from __future__ import annotations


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
