"""The interface every driver implements, in simulation and on the car."""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np


class Policy(ABC):
    """Maps one observation to one normalised action in [-1, 1]^2 = (steering, speed).

    `obs` is the env's observation dict (see RaceEnv). Recurrent policies keep their state between
    calls and forget it on `reset()`; stateless ones may ignore it.
    """

    @abstractmethod
    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        """Return the action for this observation, shape (2,), float32 in [-1, 1]."""

    def reset(self) -> None:  # noqa: B027 - stateless policies need not override it
        """Forget any recurrent state (a new episode, or a new start on the car)."""

    def prepare(self) -> None:  # noqa: B027 - most policies have nothing to do ahead
        """Do now the part of the next `act` that needs no observation (the ROS node calls it
        after publishing, so that the next scan's answer has less to compute). Optional: `act`
        gives the same result with or without it."""
