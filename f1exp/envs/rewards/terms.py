"""The reward terms. Each sees one `StepContext` and returns its unweighted value."""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class StepContext:
    """What happened in one env step, in the track's frame."""

    delta_progress: float  # lap fraction gained this step (wrap-safe, negative when backwards)
    track_length: float  # m
    dt: float  # s, control period
    speed: float  # m/s, signed along the heading
    heading_error: float  # rad, car heading minus centerline heading, wrapped to [-pi, pi)
    lateral: float  # m, > 0 = left of the centerline
    half_width: float  # m, road half-width on the car's side
    collision: bool
    action: np.ndarray  # normalised action taken this step
    prev_action: np.ndarray  # the one before it


class RewardTerm(ABC):
    def __init__(self, weight: float) -> None:
        self.weight = weight

    @abstractmethod
    def __call__(self, ctx: StepContext) -> float:
        """The term's unweighted value for this step."""


class ProgressReward(RewardTerm):
    """racecar_gym's maximize_progress: lap fraction gained (x weight, e.g. 100 per lap)."""

    def __call__(self, ctx: StepContext) -> float:
        return ctx.delta_progress


class CollisionPenalty(RewardTerm):
    """-penalty on every step that ends touching a wall."""

    def __init__(self, weight: float, penalty: float) -> None:
        super().__init__(weight)
        self.penalty = penalty

    def __call__(self, ctx: StepContext) -> float:
        return -self.penalty if ctx.collision else 0.0


class TrackSpeedReward(RewardTerm):
    """Metres gained along the centerline: speed projected on the track direction, times dt."""

    def __call__(self, ctx: StepContext) -> float:
        return ctx.speed * math.cos(ctx.heading_error) * ctx.dt


class CenterlinePenalty(RewardTerm):
    """-(lateral / half-width)^2 per second: zero on the centerline, -dt at the wall."""

    def __call__(self, ctx: StepContext) -> float:
        return -((ctx.lateral / ctx.half_width) ** 2) * ctx.dt


class ActionRatePenalty(RewardTerm):
    """-||a_t - a_{t-1}||^2: discourages chattering commands."""

    def __call__(self, ctx: StepContext) -> float:
        # plain floats: two components, where numpy's per-call overhead is most of the cost
        now, before = np.asarray(ctx.action).tolist(), np.asarray(ctx.prev_action).tolist()
        return -sum((a - b) ** 2 for a, b in zip(now, before, strict=True))
