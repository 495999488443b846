"""The interface every driver implements, in simulation and on the car."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import gymnasium as gym
import numpy as np
from omegaconf import DictConfig

from f1exp.envs.actions import ActionScaler
from f1exp.sensors.observation import ObservationContract


class Policy(ABC):
    """Maps one observation to one normalised action in [-1, 1]^2 = (steering, speed).

    `obs` is the env's observation dict (see RaceEnv). Recurrent policies keep their state between
    calls and forget it on `reset()`; stateless ones may ignore it.

    A policy that follows a path on a map sets `uses_pose = True`: its callers then add
    `obs["pose"]`, [x, y, yaw] of base_link (the rear-axle centre) in the track's frame (m, rad),
    by `with_pose`: f1exp-eval from the env's info["pose"], the ROS node from odometry. Every
    other policy sees exactly the env's observation.
    """

    uses_pose: bool = False

    @abstractmethod
    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        """Return the action for this observation, shape (2,), float32 in [-1, 1]."""

    def reset(self) -> None:  # noqa: B027 - stateless policies need not override it
        """Forget any recurrent state (a new episode, or a new start on the car)."""

    def seed(self, seed: int) -> None:  # noqa: B027 - deterministic policies draw nothing
        """Seed the policy's own random draws (an evaluation calls it with the episode's seed
        before `reset`, so that the episode repeats exactly). Apart from `reset` so that every
        driver's `reset()` keeps its signature."""

    def use_track(self, track) -> None:  # noqa: B027 - only a map-reading policy has a track
        """Drive on `track` from now on (a race on a new track every episode gives it each
        episode's): a path follower replaces its path; a LiDAR-only policy ignores it."""

    def prepare(self) -> None:  # noqa: B027 - most policies have nothing to do ahead
        """Do now the part of the next `act` that needs no observation (the ROS node calls it
        after publishing, so that the next scan's answer has less to compute). Optional: `act`
        gives the same result with or without it."""


@dataclass(frozen=True)
class PolicyContext:
    """What the caller that builds a policy knows (f1exp-eval, the trainer, the ROS node):
    every policy config node is a `_partial_` whose factory takes this as `context`."""

    observation_space: gym.spaces.Dict
    contract: ObservationContract  # what the observations and actions mean (a checkpoint's
    # policy is refused under another one)
    actions: ActionScaler  # normalised action <-> (steering angle, target speed)
    env: DictConfig  # the env settings it drives under
    device: str = "cpu"  # torch device, for learned policies
    rng: np.random.Generator | None = None  # for stochastic policies; shared when given


POSE = "pose"  # the observation key a pose-reading policy gets


def with_pose(policy: Policy, obs: dict[str, np.ndarray], pose) -> dict[str, np.ndarray]:
    """`obs` as `policy` reads it: with obs["pose"] = pose ([x, y, yaw]) if it uses the pose."""
    if not policy.uses_pose:
        return obs
    if pose is None:
        raise ValueError(
            f"{type(policy).__name__} follows a path on the map and needs the car's pose "
            "[x, y, yaw], which this caller does not have"
        )
    return {**obs, POSE: np.asarray(pose, dtype=np.float64)}
